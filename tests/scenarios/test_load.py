"""Scenario files: reading, extends/include merging, catalogue references, error messages."""

import textwrap

import numpy as np
import pytest
from pydantic import ValidationError

from seamanip.scenarios.base import ScenarioModel
from seamanip.scenarios.catalogue import deep_merge, entries
from seamanip.scenarios.load import ScenarioError, load_scenario, read_scenario_table, set_path
from seamanip.scenarios.registry import KINDS
from seamanip.scenarios.schema import (
    Probability,
    SPDMatrix3,
    SPDMatrix6,
    SymmetricPSDMatrix6,
    UnitVector3,
    Vector3,
)
from seamanip.scenarios.template import template


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


def test_deep_merge_tables_merged_lists_replaced():
    base = {"a": {"x": 1, "y": [1, 2, 3]}, "b": 1}
    over = {"a": {"y": [9]}, "c": 2}
    assert deep_merge(base, over) == {"a": {"x": 1, "y": [9]}, "b": 1, "c": 2}
    assert base == {"a": {"x": 1, "y": [1, 2, 3]}, "b": 1}  # untouched


def test_extends_chain_and_include_merge(tmp_path):
    write(tmp_path, "base.toml", """
        kind = "oscillator"
        [system]
        mass_kg = 2.0
        damping_ratio = 0.3
        [forcing]
        type = "random"
        band_rad_s = [1.0, 2.0]
    """)
    (tmp_path / "sub").mkdir()
    write(tmp_path, "sub/mid.toml", """
        extends = "../base.toml"
        [system]
        damping_ratio = 0.1
    """)
    write(tmp_path, "sub/frag.toml", """
        [simulation]
        duration_s = 3.0
    """)
    top = write(tmp_path, "sub/top.toml", """
        extends = "mid.toml"
        include = ["frag.toml"]
        [forcing]
        band_rad_s = [4.0, 5.0]
    """)
    with pytest.raises(ScenarioError) as e:  # base.toml is outside sub/: refused by default
        load_scenario(top)
    assert e.value.field == "extends" and "outside the scenario's directory tree" in str(e.value)
    assert "--allow-outside-includes" in str(e.value) and "mid.toml" in str(e.value)
    sc = load_scenario(top, allow_outside=True)
    c = sc.config
    assert c.system.mass_kg == 2.0  # from base, two levels up
    assert c.system.damping_ratio == 0.1  # mid overrides base
    assert c.forcing.type == "random"  # merged table keeps base keys
    assert c.forcing.band_rad_s == (4.0, 5.0)  # list replaced, not appended
    assert c.simulation.duration_s == 3.0  # from the include
    assert [p.name for p in sc.sources] == ["top.toml", "mid.toml", "base.toml", "frag.toml"]
    assert "extends" not in sc.table and "include" not in sc.table


def test_extends_cycle_is_one_error(tmp_path):
    write(tmp_path, "a.toml", 'extends = "b.toml"\n')
    write(tmp_path, "b.toml", 'extends = "c.toml"\n')
    write(tmp_path, "c.toml", 'extends = "a.toml"\nkind = "oscillator"\n')
    with pytest.raises(ScenarioError) as e:
        read_scenario_table(tmp_path / "a.toml")
    assert "cycle" in e.value.message and "a.toml -> b.toml -> c.toml -> a.toml" in e.value.message
    assert e.value.field == "extends"


@pytest.mark.parametrize(
    "text, field, allowed_part",
    [
        ('kind = "oscillator"\n[system]\nmass_kg = -1\n', "system.mass_kg", "> 0"),
        ('kind = "oscillator"\n[system]\nmas_kg = 1\n', "system.mas_kg", "mass_kg"),
        ('kind = "oscilator"\n', "kind", "oscillator"),
        ('[system]\nmass_kg = 1\n', "kind", "oscillator"),
        ('kind = "oscillator"\n[system]\nmass_kg = "1.0"\n', "system.mass_kg", "a number"),
        ('kind = "oscillator"\n[system]\nmass_kg = true\n', "system.mass_kg", "a number"),
        ('kind = "oscillator"\n[forcing]\nn_components = 2.5\n', "forcing.n_components", "integer"),
        ('kind = "oscillator"\n[forcing]\ntype = "white"\n', "forcing.type", "'harmonic'"),
        ('kind = "oscillator"\n[forcing]\nband_rad_s = [5.0, 1.0]\n', "forcing.band_rad_s", "low < high"),
        ('kind = "oscillator"\n[simulation]\nstep_s = 0.5\n', "simulation.step_s", "step_s <="),
        ('kind = "oscillator"\n[simulation]\nduration_s = nan\n', "simulation.duration_s", "number"),
        ('kind = "oscillator"\nsystem = "nope"\n', "system", "lightly_damped_1Hz"),
        ('kind = "oscillator"\ndescription = 3\n', "description", "string"),
    ],
)
def test_error_names_field_value_and_allowed(tmp_path, text, field, allowed_part):
    f = write(tmp_path, "bad.toml", text)
    with pytest.raises(ScenarioError) as e:
        load_scenario(f)
    err = e.value
    assert err.file == str(f)
    assert err.field == field
    assert allowed_part in err.allowed
    line = err.format()
    assert "\n" not in line and line.startswith(str(f)) and field in line


def test_unknown_key_did_you_mean(tmp_path):
    f = write(tmp_path, "bad.toml", 'kind = "oscillator"\n[simulation]\nduraton_s = 1\n')
    with pytest.raises(ScenarioError) as e:
        load_scenario(f)
    assert "did you mean 'duration_s'" in e.value.message
    assert "known keys:" in e.value.allowed


def test_toml_syntax_error_has_line_and_column(tmp_path):
    f = write(tmp_path, "bad.toml", 'kind = "oscillator"\n\n[system\nmass_kg = 1\n')
    with pytest.raises(ScenarioError) as e:
        load_scenario(f)
    assert (e.value.line, e.value.column) == (3, 8)
    assert e.value.format().startswith(f"{f}:3:8: TOML syntax error")


def test_missing_file_and_bad_extends(tmp_path):
    with pytest.raises(ScenarioError, match="file not found"):
        load_scenario(tmp_path / "nothere.toml")
    f = write(tmp_path, "a.toml", 'extends = "missing.toml"\nkind = "oscillator"\n')
    with pytest.raises(ScenarioError) as e:
        load_scenario(f)
    assert e.value.field == "extends" and e.value.value == "missing.toml"
    f = write(tmp_path, "b.toml", 'extends = 3\nkind = "oscillator"\n')
    with pytest.raises(ScenarioError) as e:
        load_scenario(f)
    assert e.value.field == "extends"


def test_catalogue_reference_by_name_and_from(tmp_path):
    f = write(tmp_path, "a.toml", 'kind = "oscillator"\nsystem = "overdamped_1Hz"\n')
    assert load_scenario(f).config.system.damping_ratio == 2.5
    f = write(tmp_path, "b.toml", """
        kind = "oscillator"
        [system]
        from = "critically_damped_1Hz"
        mass_kg = 4.0
    """)
    s = load_scenario(f).config.system
    assert (s.mass_kg, s.damping_ratio) == (4.0, 1.0)
    assert s.stiffness_N_m == pytest.approx((2 * np.pi) ** 2)
    assert {e.name for e in entries("oscillators")} >= {"lightly_damped_1Hz", "overdamped_1Hz"}


def test_set_path_turns_catalogue_name_into_from():
    t = {"kind": "oscillator", "system": "overdamped_1Hz"}
    t2 = set_path(t, "system.mass_kg", 3.0)
    assert t2["system"] == {"from": "overdamped_1Hz", "mass_kg": 3.0}
    assert t["system"] == "overdamped_1Hz"


class _M(ScenarioModel):
    I3: SPDMatrix3 = (1.0, 2.0, 3.0)
    M6: SPDMatrix6 = (1.0,) * 6
    D6: SymmetricPSDMatrix6 = (0.0,) * 6
    v: Vector3 = (0.0, 0.0, 0.0)
    u: UnitVector3 = (0.0, 3.0, 4.0)
    p: Probability = 0.5


def test_schema_types_accept_and_normalise():
    m = _M()
    assert m.I3 == ((1.0, 0, 0), (0, 2.0, 0), (0, 0, 3.0))
    assert m.u == pytest.approx((0.0, 0.6, 0.8))
    rng = np.random.default_rng(0)
    A = rng.normal(size=(6, 6))
    spd = A @ A.T + 6 * np.eye(6)
    assert np.allclose(_M(M6=spd.tolist()).M6, spd)


@pytest.mark.parametrize(
    "kw, text",
    [
        ({"I3": [[1, 2, 0], [2, 1, 0], [0, 0, 1]]}, "not positive-definite"),
        ({"I3": [[1, 2, 0], [0, 1, 0], [0, 0, 1]]}, "not symmetric"),
        ({"I3": [[1, 0], [0, 1]]}, "shape"),
        ({"I3": [["1", 0, 0], [0, 1, 0], [0, 0, 1]]}, "not a numeric matrix"),
        ({"M6": [1, 1, 1, 1, 1, 0]}, "not positive-definite"),
        ({"D6": [1, 1, 1, 1, 1, -1e-3]}, "not positive semi-definite"),
        ({"u": [0, 0, 0]}, "vector is zero"),
        ({"v": [0, 0, float("inf")]}, "non-finite"),
        ({"p": 1.5}, "less than or equal"),
    ],
)
def test_schema_types_reject(kw, text):
    with pytest.raises(ValidationError, match=text):
        _M(**kw)


@pytest.mark.parametrize("kind", sorted(KINDS))
def test_init_template_validates_when_reread(tmp_path, kind):
    text = template(kind)
    assert f'kind = "{kind}"' in text
    f = tmp_path / f"{kind}.toml"
    f.write_text(text)
    sc = load_scenario(f)
    assert sc.kind == kind
    # the template's values are the Config's defaults (where the Config has all defaults)
    try:
        default = type(sc.config).model_validate({"kind": kind})
    except ValidationError:
        default = None
    if default is not None:
        assert sc.config == default


class _A(ScenarioModel):
    a_kg: float = 1.0


class _B(ScenarioModel):
    b_m: float = 1.0


class _U(ScenarioModel):
    part: _A | _B = _A()


@pytest.mark.parametrize("data, field, message", [
    ({"part": {"b_m": -1, "zz": 2}}, "part.zz", "unknown key"),  # B meant: 1 error vs 2
    ({"part": {"b_m": "x"}}, "part.b_m", "wrong type"),  # a key some member knows wins
])
def test_union_errors_blame_the_member_meant(data, field, message):
    from seamanip.scenarios.load import error_from_validation

    with pytest.raises(ValidationError) as e:
        _U.model_validate(data)
    err = error_from_validation(e.value, _U, "f.toml")
    assert err.field == field and err.message.startswith(message)
