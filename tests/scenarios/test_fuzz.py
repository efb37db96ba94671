"""Fuzz: >= 300 malformed or out-of-range scenario files through `seamanip check` and `run`.

Each generated file has exactly one defect (TOML syntax, wrong type, out-of-range value,
unknown key, missing or unknown kind, bad extends, bad sweep table). Both commands must
exit 2 with one line on stderr naming the field (or the line of a syntax error), print no
traceback and nothing on stdout, and leave no output directory behind.
"""

import contextlib
import io
import math
import os
import tempfile
import time
from pathlib import Path

import pytest
import tomli_w
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from seamanip.cli import main

BASE = {
    "kind": "oscillator",
    "system": {"mass_kg": 1.0, "stiffness_N_m": 39.5, "damping_ratio": 0.05},
    "initial": {"x0_m": 0.1, "v0_m_s": 0.0},
    "forcing": {"type": "random", "amplitude_N": 1.0, "frequency_rad_s": 6.0, "phase_rad": 0.0,
                "band_rad_s": [3.0, 9.0], "n_components": 8, "seed": 1},
    "simulation": {"method": "rk4", "step_s": 0.001, "duration_s": 0.5,
                   "rtol": 1e-9, "atol": 1e-12},
    "outputs": {"dt_s": 0.001, "figures": True, "csv": False},
}
TABLES = {k: set(v) for k, v in BASE.items() if isinstance(v, dict)}
TOP_KEYS = {"kind", "extends", "include", "sweep", "description", *TABLES}

wrong_type = st.one_of(
    st.text(max_size=6),
    st.booleans(),
    st.lists(st.integers(-5, 5), min_size=0, max_size=3),
    st.dictionaries(st.sampled_from(["a", "b"]), st.integers(0, 3), min_size=1, max_size=2),
)
non_finite = st.sampled_from([math.nan, math.inf, -math.inf])
positive_bad = st.one_of(st.floats(max_value=0.0, allow_nan=False), st.integers(max_value=0),
                         non_finite, wrong_type)
nonneg_bad = st.one_of(st.floats(max_value=-1e-300, allow_nan=False),
                       st.integers(max_value=-1), non_finite, wrong_type)
finite_bad = st.one_of(non_finite, wrong_type)
posint_bad = st.one_of(st.integers(max_value=0), st.floats(0.5, 100).filter(lambda x: x != int(x)),
                       st.floats(1, 100).map(float), st.booleans(), st.text(max_size=4))
seed_bad = st.one_of(st.integers(max_value=-1), st.integers(2**32, 2**62), st.floats(0.5, 1e3),
                     st.booleans(), st.text(max_size=4))
band_bad = st.one_of(
    st.lists(st.floats(0.1, 10), max_size=5).filter(lambda v: len(v) != 2),
    st.tuples(st.floats(1, 10), st.floats(1, 10)).filter(lambda t: t[0] >= t[1]).map(list),
    st.tuples(st.floats(max_value=0, allow_nan=False), st.floats(1, 10)).map(list),
    st.lists(st.text(max_size=3), min_size=2, max_size=2),
    st.floats(1, 10), st.text(max_size=3),
)


def literal_bad(valid):
    return st.one_of(st.text(max_size=8).filter(lambda s: s not in valid), st.integers(),
                     st.booleans())


FIELDS = {
    "system.mass_kg": positive_bad,
    "system.stiffness_N_m": positive_bad,
    "system.damping_ratio": nonneg_bad,
    "initial.x0_m": finite_bad,
    "initial.v0_m_s": finite_bad,
    "forcing.type": literal_bad({"none", "harmonic", "random"}),
    "forcing.amplitude_N": nonneg_bad,
    "forcing.frequency_rad_s": positive_bad,
    "forcing.phase_rad": finite_bad,
    "forcing.band_rad_s": band_bad,
    "forcing.n_components": posint_bad,
    "forcing.seed": seed_bad,
    "simulation.method": literal_bad({"rk4", "dop853", "rk45", "radau"}),
    "simulation.step_s": st.one_of(positive_bad, st.floats(0.4, 100.0)),  # > rk4 stable step
    "simulation.duration_s": positive_bad,
    "simulation.rtol": positive_bad,
    "simulation.atol": positive_bad,
    "outputs.dt_s": positive_bad,
}


def base():
    return {k: (dict(v) if isinstance(v, dict) else v) for k, v in BASE.items()}


def dump(t):
    return tomli_w.dumps(t)


@st.composite
def bad_value(draw):
    path = draw(st.sampled_from(sorted(FIELDS)))
    value = draw(FIELDS[path])
    t = base()
    sec, key = path.split(".")
    t[sec][key] = value
    return {"main.toml": dump(t)}, [path]


@st.composite
def unknown_key(draw):
    table = draw(st.sampled_from(["", *sorted(TABLES)]))
    known = TOP_KEYS if table == "" else TABLES[table]
    mode = draw(st.sampled_from(["random", "typo"]))
    if mode == "typo":
        k = draw(st.sampled_from(sorted(known - {"extends", "include", "sweep"})))
        i = draw(st.integers(0, len(k) - 1))
        c = draw(st.sampled_from("abcdefghijklmnopqrstuvwxyz_0123456789"))
        key = k[:i] + c + k[i + 1:]
    else:
        key = draw(st.from_regex(r"[a-z][a-z0-9_]{0,10}", fullmatch=True))
    if key in known:
        key = key + "_zz"
    t = base()
    if table:
        t[table][key] = 1
    else:
        t[key] = 1
    return {"main.toml": dump(t)}, [f"{table}.{key}" if table else key]


@st.composite
def bad_kind(draw):
    t = base()
    mode = draw(st.sampled_from(["missing", "string", "type"]))
    if mode == "missing":
        del t["kind"]
    elif mode == "string":
        t["kind"] = draw(st.text(max_size=12).filter(lambda s: s != "oscillator"))
    else:
        t["kind"] = draw(st.one_of(st.integers(), st.booleans(), st.lists(st.integers(), max_size=2)))
    return {"main.toml": dump(t)}, ["kind"]


@st.composite
def bad_extends(draw):
    t = base()
    mode = draw(st.sampled_from(["missing", "type", "self", "cycle", "many"]))
    files = {}
    if mode == "missing":
        t["extends"] = draw(st.from_regex(r"[a-z]{1,8}\.toml", fullmatch=True))
    elif mode == "type":
        t["extends"] = draw(st.one_of(st.integers(), st.booleans(),
                                      st.lists(st.integers(), min_size=1, max_size=2)))
    elif mode == "self":
        t["extends"] = "main.toml"
    elif mode == "cycle":
        t["extends"] = "other.toml"
        files["other.toml"] = 'extends = "main.toml"\n'
    else:
        files["a.toml"] = files["b.toml"] = 'kind = "oscillator"\n'
        t["extends"] = ["a.toml", "b.toml"]
    files["main.toml"] = dump(t)
    return files, ["extends"]


BROKEN = ["= 1", "key =", "[unclosed", 'x = "unterminated', "x = [1, 2", "a..b = 1",
          "x = 1 2", "[[system]]", 'kind = "oscillator"', "mass_kg = 1\nmass_kg = 2", "x = 0x",
          "x = 1.", "x = {a = 1", "@", "]"]


@st.composite
def syntax_error(draw):
    lines = dump(base()).splitlines()
    frag = draw(st.sampled_from(BROKEN))
    pos = draw(st.integers(0, len(lines)))
    if frag.startswith("kind"):
        pos = 0  # a duplicate top-level key
    elif frag == "[[system]]":
        pos = len(lines)  # redefines the table [system] as an array: after the original
    lines.insert(pos, frag)
    return {"main.toml": "\n".join(lines) + "\n"}, ["TOML syntax error"]


@st.composite
def bad_section(draw):
    sec = draw(st.sampled_from(sorted(TABLES)))
    t = base()
    t[sec] = draw(st.one_of(st.integers(), st.booleans(), st.lists(st.integers(), max_size=2),
                            st.text(max_size=6)))
    return {"main.toml": dump(t)}, [sec]


@st.composite
def bad_sweep(draw):
    t = base()
    mode = draw(st.sampled_from(["spec", "range", "path", "random", "samples", "key"]))
    if mode == "spec":
        t["sweep"] = {"grid": {"system.mass_kg": draw(st.one_of(
            st.just([]), st.text(max_size=3), st.integers(),
            st.just({"linspace": [0, 1]}), st.just({"range": [3, 1]}), st.just({"log": [1, 2]})))}}
        expect = ["sweep.grid.system.mass_kg"]
    elif mode == "range":
        t["sweep"] = {"grid": {"system.mass_kg": [1.0, draw(st.floats(max_value=0, allow_nan=False))]}}
        expect = ["system.mass_kg"]
    elif mode == "path":
        key = draw(st.sampled_from(["system.mas_kg", "sistem.mass_kg", "forcing.sed"]))
        t["sweep"] = {"grid": {key: [1, 2]}}
        expect = [key.split(".")[0] + "." if key.startswith("sistem") else key, "sistem"]
    elif mode == "random":
        t["sweep"] = {"random": {"samples": 3, "forcing.seed": draw(st.sampled_from(
            [{"uniform": [2, 1]}, {"integers": [5, 5]}, {"normal": [0, -1]}, {"beta": [1, 2]},
             [1, 2], {"loguniform": [0, 1]}]))}}
        expect = ["sweep.random.forcing.seed"]
    elif mode == "samples":
        t["sweep"] = {"random": {"samples": draw(st.one_of(st.integers(max_value=0), st.text(max_size=2),
                                                           st.floats(0.5, 3))),
                                 "forcing.seed": {"integers": [0, 9]}}}
        expect = ["sweep.random.samples"]
    else:
        t["sweep"] = {"grd": {"system.mass_kg": [1.0]}}
        expect = ["sweep.grd"]
    return {"main.toml": dump(t)}, expect


bad_scenario = st.one_of(bad_value(), unknown_key(), bad_kind(), bad_extends(), syntax_error(),
                         bad_section(), bad_sweep())


def call(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


def test_fuzz_malformed_scenarios_exit_2_naming_the_field():
    count = {"files": 0}

    @given(case=bad_scenario)
    @settings(max_examples=320, deadline=None, database=None,
              suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
    def check_one(case):
        files, expect = case
        with tempfile.TemporaryDirectory() as d:
            d = Path(d)
            for name, text in files.items():
                (d / name).write_text(text)
            f = str(d / "main.toml")
            out_dir = d / "out"
            for argv in (["check", f], ["run", f, "--out", str(out_dir), "--quiet"]):
                rc, so, se = call(argv)
                msg = f"{argv[0]} {files['main.toml']!r}: rc={rc} stderr={se!r}"
                assert rc == 2, msg
                assert "Traceback" not in se, msg
                assert se.count("\n") == 1 and se.startswith(f"seamanip {argv[0]}: error: "), msg
                assert so == "", msg
                assert any(e in se for e in expect), msg
            assert sorted(p.name for p in d.iterdir()) == sorted(files), "output left behind"
        count["files"] += 1

    check_one()
    assert count["files"] >= 300


# --- the corpus of the hostile-input probe (issue "Nothing lost, nothing silently wrong") ---

OSC = 'kind = "oscillator"\n'
DEEP = 5000


def _SCEN(name: str) -> str:
    return (Path(__file__).resolve().parents[2] / "scenarios" / f"{name}.toml").read_text()



CORPUS = {
    # item 7: check must refuse what run would reject late or what exhausts the machine
    "nul_in_description": (OSC + 'description = "a\\u0000b"\n', ["description", "\\x00"]),
    "esc_in_description": (OSC + 'description = "\\u001b[2J"\n', ["description", "\\x1b"]),
    "bidi_override_value": (OSC + '[forcing]\ntype = "harmonic\\u202e"\n', ["forcing.type"]),
    "x0_1e308": (OSC + "[initial]\nx0_m = 1e308\n", ["initial.x0_m", "1e+15"]),
    "x0_1e307": (OSC + "[initial]\nx0_m = -1e307\n", ["initial.x0_m"]),
    "int_beyond_int64": (OSC + "[initial]\nx0_m = 99999999999999999999\n",
                         ["initial.x0_m", "64 bits"]),
    "n_components_4.6e18": (OSC + "[forcing]\ntype = \"random\"\nn_components = "
                            "4600000000000000000\n", ["forcing.n_components", "--allow-large"]),
    "output_dt_1e-9": ('kind = "rov_vehicle"\n[outputs]\ndt_s = 1e-9\n',
                       ["outputs.dt_s", "samples", "--allow-large"]),
    "rk4_steps_1e-9": (OSC + "[simulation]\nstep_s = 1e-9\nduration_s = 100.0\n",
                       ["simulation.step_s"]),
    "dt_10_duration_0.5": (OSC + '[simulation]\nmethod = "dop853"\nstep_s = 10.0\n'
                           "duration_s = 0.5\n", ["simulation.step_s", "duration_s = 0.5"]),
    "renamed_key": (OSC + "[integration]\ndt_s = 0.001\n",
                    ["integration.dt_s", "renamed to simulation.step_s"]),
    "inertia_100_1_1": ('kind = "rov_vehicle"\n[vehicle]\ninertia_cg_kg_m2 = [100.0, 1.0, 1.0]\n',
                        ["vehicle.inertia_cg_kg_m2", "triangle inequality"]),
    "sweep_linspace_1e9": (OSC + '[sweep.grid]\n"system.mass_kg" = {linspace = [1.0, 2.0, '
                           "1000000000]}\n", ["sweep.grid.system.mass_kg", "--allow-large"]),
    "sweep_samples_1e9": (OSC + '[sweep.random]\nsamples = 1000000000\n"forcing.seed" = '
                          "{integers = [0, 9]}\n", ["sweep.random.samples", "--allow-large"]),
    "sweep_1e6_cases": (OSC + '[sweep.grid]\n"system.mass_kg" = {linspace = [1.0, 2.0, 1000]}\n'
                        '"initial.x0_m" = {linspace = [0.0, 1.0, 1000]}\n',
                        ["sweep", "number of cases too large (1000000)"]),
    "sweep_range_step_0": (OSC + '[sweep.grid]\n"forcing.n_components" = {range = [1, 9, 0]}\n',
                           ["sweep.grid.forcing.n_components", "step"]),
    "sweep_range_1e12": (OSC + '[sweep.grid]\n"forcing.n_components" = {range = [1, '
                         "1000000000000]}\n", ["sweep.grid.forcing.n_components"]),
    "sweep_integers_beyond_int64": (OSC + '[sweep.random]\nsamples = 2\n"forcing.seed" = '
                                    "{integers = [0, 18446744073709551616]}\n",
                                    ["sweep.random", "64 bits"]),
    "nested_arrays_5000": (OSC + "x = " + "[" * DEEP + "]" * DEEP + "\n", ["nested too deeply"]),
    "nested_tables_5000": (OSC + "x = " + "{a = " * DEEP + "1" + "}" * DEEP + "\n",
                           ["nested too deeply"]),
    "dotted_key_5000": (OSC + ".".join(["a"] * DEEP) + " = 1\n", ["nested too deeply"]),
    "table_header_5000": (OSC + "[" + ".".join(["a"] * DEEP) + "]\n", ["nested too deeply"]),
    # item 7: a step and a duration: the duration a whole number of steps, in every kind
    "osc_step_not_dividing_duration": (OSC + "[simulation]\nstep_s = 0.3\nduration_s = 1.0\n",
                                       ["simulation.step_s", "whole number of steps"]),
    **{f"{kind}_output_dt_not_dividing_duration": (
        f'kind = "{kind}"\n[simulation]\nduration_s = 10.0\n[outputs]\ndt_s = 0.3\n',
        ["outputs.dt_s", "whole number of steps", "got 0.3"])
       for kind in ("rov_vehicle", "rov_camera", "rov_camera_stabilised", "rov_tether_payout",
                    "ship_arm_aiming")},
    "assembly_output_dt_not_dividing_duration": (
        _SCEN("assembly_bluerov2_arm").replace("[outputs]\ndt_s = 0.1", "[outputs]\ndt_s = 0.3"),
        ["outputs.dt_s", "whole number of steps"]),
    "aiming_step_longer_than_duration": (
        'kind = "ship_arm_aiming"\n[simulation]\nduration_s = 10.0\nstep_s = 20.0\n',
        ["simulation.step_s", "longer than"]),
    "payout_coupling_longer_than_duration": (
        'kind = "rov_tether_payout"\n[simulation]\nduration_s = 1.0\nstep_s = 2.0\n',
        ["simulation.step_s", "step longer than the duration"]),
    # item 2: a coupling step above the stable step of the blocks it advances, refused by
    # check (before the tether's static solve), naming the bound
    "payout_coupling_above_stable_step": (
        'kind = "rov_tether_payout"\n[simulation]\nduration_s = 1.0\nstep_s = 0.05\n',
        ["simulation.step_s", "winch drum", "got 0.05", "step_s <= 0.01245 s"]),
    "payout_coupling_above_motor_step": (
        'kind = "rov_tether_payout"\n[winch]\ndrum_inertia_kg_m2 = 50.0\n'
        '[simulation]\nduration_s = 1.0\nstep_s = 0.03\n',
        ["simulation.step_s", "thruster motors", "step_s <= 0.0181 s"]),
    "rov_vehicle_rk4_step_above_stable_step": (
        'kind = "rov_vehicle"\n[simulation]\nmethod = "rk4"\nstep_s = 0.1\n',
        ["simulation.step_s", "stable RK4 step (the thrusters mode", "got 0.1",
         "allowed: <= 0.0181 s"]),
    # item 3: a tether without a static shape (the solve does not converge): refused by
    # check too, before the run
    "payout_static_solve_fails": (
        'kind = "rov_tether_payout"\n[tether]\nEA_N = 1e11\n',
        ["tether.EA_N", "static shape", "got 100000000000.0"]),
    "assembly_step_above_stable_step": (
        _SCEN("assembly_bluerov2_arm").replace("step_s = 0.0025", "step_s = 0.05"),
        ["simulation.step_s", "stable RK4 step (the thrusters mode", "got 0.05",
         "allowed: <= 0.003893 s"]),
    "ship_rov_step_above_stable_step": (
        _SCEN("ship_rov_deployed").replace("step_s = 0.01", "step_s = 0.05")
        .replace("rate_hz = 50.0", "rate_hz = 10.0"),
        ["simulation.step_s", "stable RK4 step (the winch mode", "got 0.05",
         "allowed: <= 0.01247 s"]),
    "inertia_100_1_1_assembly_link": (
        _SCEN("assembly_bluerov2_arm").replace("inertia_kg_m2 = [2e-4, 9.5e-3, 9.5e-3]",
                                               "inertia_kg_m2 = [100.0, 1.0, 1.0]"),
        ["chains[0].dh[0].inertia_kg_m2", "triangle inequality"]),
    # item 2: tolerances that let the error be the size of the motion; a stiff system for
    # an explicit method (minutes of steps, silently)
    "rtol_atol_1": (OSC + '[simulation]\nmethod = "dop853"\nrtol = 1.0\natol = 1.0\n',
                    ["simulation.rtol", "<= 0.01"]),
    "atol_1_m": (OSC + '[simulation]\nmethod = "dop853"\natol = 1.0\n',
                 ["simulation.atol", "0.1 % of the motion"]),
    "rov_vehicle_rtol_1": ('kind = "rov_vehicle"\n[simulation]\nrtol = 1.0\n',
                           ["simulation.rtol", "<= 0.01"]),
    "stiff_dop853": (OSC + "[system]\nstiffness_N_m = 1e12\ndamping_ratio = 1.0\n"
                     '[simulation]\nmethod = "dop853"\nduration_s = 1.0\n',
                     ["simulation.method", "stiff", "radau"]),
    # item 3: a servo bandwidth its sampled loop cannot hold (diverged at run time)
    "aiming_omega_n_2000": ('kind = "ship_arm_aiming"\n[controller]\nomega_n_rad_s = 2000.0\n',
                            ["controller.omega_n_rad_s", "unstable", "omega_n_rad_s < 50"]),
    # item 8: names and values that reach the terminal
    "key_with_newline": (OSC + '[system]\n"mass\\nkg" = 1.0\n', ["system.mass\\nkg"]),
    "key_with_escape": (OSC + '[system]\n"\\u001b[31mred" = 1.0\n', ["\\x1b[31mred"]),
    "extends_absolute": (OSC + 'extends = "/etc/hostname"\n', ["extends", "outside"]),
    "extends_dotdot": ('extends = "../outside.toml"\n', ["extends", "outside",
                                                         "--allow-outside-includes"]),
    "include_dotdot": (OSC + 'include = ["sub/../../outside.toml"]\n', ["include", "outside"]),
}


@pytest.mark.parametrize("name", sorted(CORPUS))
def test_issue_corpus_refused_by_check_and_run(tmp_path, name):
    text, expect = CORPUS[name]
    d = tmp_path / "d"
    d.mkdir()
    (tmp_path / "outside.toml").write_text(OSC)
    f = d / "main.toml"
    f.write_text(text)
    for argv in (["check", str(f)], ["run", str(f), "--out", str(d / "out"), "--quiet"]):
        rc, so, se = call(argv)
        msg = f"{name} {argv[0]}: rc={rc} stderr={se!r}"
        assert rc == 2 and so == "", msg
        assert se.count("\n") == 1 and se.startswith(f"seamanip {argv[0]}: error: "), msg
        assert "Traceback" not in se and "\x1b" not in se and "\x00" not in se, msg
        assert se.isprintable() or se[:-1].isprintable(), msg
        for e in expect:
            assert e in se, (e, msg)
    assert sorted(p.name for p in d.iterdir()) == ["main.toml"], "output left behind"


def test_allow_large_and_allow_outside_lift_their_bounds(tmp_path):
    big = tmp_path / "big.toml"
    big.write_text(OSC + "[forcing]\ntype = \"random\"\nn_components = 2000000\n"
                   "[simulation]\nduration_s = 0.01\n")
    assert call(["check", str(big)])[0] == 2
    assert call(["check", str(big), "--allow-large"])[0] == 0
    (tmp_path / "d").mkdir()
    f = tmp_path / "d" / "main.toml"
    f.write_text('extends = "../base.toml"\n')
    (tmp_path / "base.toml").write_text(OSC)
    assert call(["check", str(f)])[0] == 2
    assert call(["check", str(f), "--allow-outside-includes"])[0] == 0
    # a symbolic link inside the tree that leads out of it is outside too
    (tmp_path / "d" / "link.toml").symlink_to(tmp_path / "base.toml")
    f.write_text('extends = "link.toml"\n')
    rc, so, se = call(["check", str(f)])
    assert rc == 2 and "outside" in se
    (tmp_path / "d" / "sub").mkdir()
    (tmp_path / "d" / "sub" / "frag.toml").write_text("[initial]\nx0_m = 0.2\n")
    f.write_text(OSC + 'include = ["sub/frag.toml"]\n')
    assert call(["check", str(f)])[0] == 0


def test_main_file_must_be_a_bounded_regular_file(tmp_path):
    loop = tmp_path / "loop.toml"
    loop.symlink_to(tmp_path / "loop2.toml")
    (tmp_path / "loop2.toml").symlink_to(loop)
    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    huge = tmp_path / "huge.toml"
    huge.write_text(OSC + "# " + "x" * (2 * 1024 * 1024) + "\n")
    dangling = tmp_path / "dangling.toml"
    dangling.symlink_to(tmp_path / "nowhere.toml")
    inc_fifo = tmp_path / "inc_fifo.toml"
    inc_fifo.write_text(OSC + 'include = ["fifo.toml"]\n')
    esc = tmp_path / "ma\x1b[31min.toml"
    esc.write_text(OSC + "[system]\nmass_kg = -1.0\n")
    cases = [(loop, "symbolic links"), (fifo, "FIFO"), (Path("/dev/zero"), "device"),
             (huge, "too large"), (dangling, "dangling"), (tmp_path, "directory"),
             (esc, "\\x1b[31m"), (inc_fifo, "FIFO")]
    for path, word in cases:
        for argv in (["check", str(path)], ["run", str(path), "--out", str(tmp_path / "o")]):
            t0 = time.monotonic()
            rc, so, se = call(argv)
            assert time.monotonic() - t0 < 10, "read something it should have refused"
            assert rc == 2 and se.count("\n") == 1 and word in se, (path, se)
            assert "\x1b" not in se and "Traceback" not in se, se
    assert not (tmp_path / "o").exists()
