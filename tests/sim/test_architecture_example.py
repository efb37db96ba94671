"""The worked kind of docs/architecture.md runs as written (the doc cannot drift)."""

import re
import sys
import types
from pathlib import Path

import numpy as np

DOC = Path(__file__).resolve().parents[2] / "docs" / "architecture.md"


def test_worked_kind_runs_and_holds_its_heading():
    text = DOC.read_text()
    code = re.search(r"```python\n(\"\"\"Scenario kind ``vehicle_heading``.*?)```", text,
                     re.S).group(1)
    assert len(code.splitlines()) < 120
    mod = types.ModuleType("vehicle_heading_example")
    sys.modules[mod.__name__] = mod
    exec(compile(code, str(DOC), "exec"), mod.__dict__)
    from seamanip.scenarios.base import RunContext

    cfg = mod.Config(simulation={"duration_s": 40.0})
    res = mod.run(cfg, RunContext())
    assert res.complete
    assert abs(res.summary["final_heading_error_deg"]) < 2.0
    assert np.all(np.isfinite(res.dataset["yaw"].values))
