"""Sweeps on batch queues: the [sweep.cluster] table, --dry-run's job script, --cluster."""

import sys
import textwrap

import pytest

from seamanip.cli import main
from seamanip.scenarios.load import ScenarioError, load_scenario
from seamanip.studies.cluster import job_kwargs, job_script
from seamanip.studies.sweep import plan_sweep

pytest.importorskip("dask_jobqueue", reason="the [cluster] extra (in [test]) is not installed")

BASE = """\
kind = "oscillator"
[simulation]
duration_s = 0.2
[sweep.grid]
"initial.x0_m" = [0.1, 0.2, 0.3]
"""

CLUSTER = """\
[sweep.cluster]
queue = "compute"
account = "proj042"
cores = 8
memory_GiB = 16.0
walltime_s = 7200
jobs = 3
job_extra_directives = ["{extra}"]
job_script_prologue = ["module load python/3.11", "source /opt/venv/bin/activate"]
"""


def write(tmp_path, cluster=CLUSTER, extra="--qos=normal"):
    f = tmp_path / "s.toml"
    f.write_text(BASE + cluster.format(extra=extra))
    return f


def worker_line(n_workers=8, memory="2.00GiB"):
    nworkers = f"--nworkers {n_workers} " if n_workers > 1 else ""
    return (f"{sys.executable} -m distributed.cli.dask_worker tcp://<scheduler-address>:8786 "
            f"--name dummy-name --nthreads 1 --memory-limit {memory} {nworkers}"
            "--nanny --death-timeout 60")


def dry_run(tmp_path, capsys, system, f):
    out = tmp_path / "o"
    assert main(["sweep", str(f), "--out", str(out), "--cluster", system, "--dry-run"]) == 0
    text = capsys.readouterr().out
    assert not out.exists()  # nothing written, nothing submitted
    return text.splitlines()


def test_dry_run_slurm_script_line_by_line(tmp_path, capsys):
    lines = dry_run(tmp_path, capsys, "slurm", write(tmp_path))
    assert lines[0] == "sweep s.toml: 3 cases, 0 stored, 0 recorded failed; would compute 3 " \
        f"into {tmp_path / 'o'}"
    assert lines[1] == ("would start a Dask scheduler here and submit 3 slurm job(s) with "
                        "sbatch (8 worker process(es) each), each running this script:")
    assert lines[2:] == [
        "#!/usr/bin/env bash",
        "",
        "#SBATCH -J seamanip-sweep",
        "#SBATCH -p compute",             # queue
        "#SBATCH -A proj042",             # account
        "#SBATCH -n 1",
        "#SBATCH --cpus-per-task=8",      # cores
        "#SBATCH --mem=16G",              # memory_GiB
        "#SBATCH -t 02:00:00",            # walltime_s = 7200
        "#SBATCH --qos=normal",           # job_extra_directives
        "module load python/3.11",        # job_script_prologue
        "source /opt/venv/bin/activate",
        worker_line(),                    # 8 single-threaded workers sharing 16 GiB
    ]


def test_dry_run_pbs_script_line_by_line(tmp_path, capsys):
    f = write(tmp_path, CLUSTER.replace("cores = 8", "cores = 8\nprocesses = 4"),
              extra="-l place=scatter")
    lines = dry_run(tmp_path, capsys, "pbs", f)
    assert "submit 3 pbs job(s) with qsub (4 worker process(es) each)" in lines[1]
    assert lines[2:] == [
        "#!/usr/bin/env bash",
        "",
        "#PBS -N seamanip-sweep",
        "#PBS -q compute",
        "#PBS -A proj042",
        "#PBS -l select=1:ncpus=8:mem=16GB",   # cores, memory_GiB
        "#PBS -l walltime=02:00:00",
        "#PBS -l place=scatter",
        "module load python/3.11",
        "source /opt/venv/bin/activate",
        worker_line(4, "4.00GiB").replace("--nthreads 1", "--nthreads 2"),
    ]


def test_minimal_table_defaults(tmp_path, capsys):
    f = write(tmp_path, "[sweep.cluster]\n")
    lines = dry_run(tmp_path, capsys, "slurm", f)
    assert "#SBATCH -p" not in "\n".join(lines) and "#SBATCH -A" not in "\n".join(lines)
    assert "#SBATCH --cpus-per-task=1" in lines and "#SBATCH --mem=4G" in lines
    assert "#SBATCH -t 01:00:00" in lines and worker_line(1, "4.00GiB") in lines


def test_dry_run_script_is_the_clusters_own(tmp_path):
    """The dry run's script is what dask-jobqueue's cluster.job_script() gives (a started
    scheduler, no job submitted), the scheduler's address put in place of the placeholder."""
    import logging

    from dask_jobqueue import PBSCluster, SLURMCluster

    cfg = plan_sweep(load_scenario(write(tmp_path))).cluster
    for system, cls in (("slurm", SLURMCluster), ("pbs", PBSCluster)):
        with cls(silence_logs=logging.ERROR, scheduler_options={
                "dashboard_address": ":0", "host": "127.0.0.1"}, **job_kwargs(cfg)) as c:
            assert c.job_script() == job_script(system, cfg, address=c.scheduler.address)


@pytest.mark.parametrize("table, field, text", [
    ("cores = 0", "sweep.cluster.cores", "got 0; allowed: a number > 0"),
    ("memory_GiB = -1.0", "sweep.cluster.memory_GiB", "got -1.0; allowed: a number > 0"),
    ('walltime_s = "2:00:00"', "sweep.cluster.walltime_s", "an integer"),
    ('quue = "x"', "sweep.cluster.quue", "did you mean 'queue'"),
    ("cores = 2\nprocesses = 3", "sweep.cluster.processes", "more worker processes than cores"),
    ('job_extra_directives = ["--qos=a\\n#SBATCH --x"]', "sweep.cluster.job_extra_directives",
     "not a one-line text"),
    ('queue = ""', "sweep.cluster.queue", "not a one-line text"),
])
def test_bad_table_is_one_line(tmp_path, capsys, table, field, text):
    f = write(tmp_path, "[sweep.cluster]\n" + table + "\n")
    with pytest.raises(ScenarioError) as e:
        plan_sweep(load_scenario(f))
    assert e.value.field == field and text in e.value.format(), e.value.format()
    assert main(["check", str(f)]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and field in err and "Traceback" not in err


def test_cluster_errors_before_anything_is_written(tmp_path, capsys, monkeypatch):
    out = tmp_path / "o"
    plain = tmp_path / "plain.toml"
    plain.write_text(BASE)
    assert main(["sweep", str(plain), "--out", str(out), "--cluster", "slurm"]) == 2
    assert "needs a [sweep.cluster] table" in capsys.readouterr().err
    f = write(tmp_path)
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))  # no sbatch here
    assert main(["sweep", str(f), "--out", str(out), "--cluster", "slurm"]) == 2
    err = capsys.readouterr().err
    assert "`sbatch` not found on PATH" in err and len(err.strip().splitlines()) == 1
    assert main(["sweep", str(f), "--out", str(out), "--cluster", "pbs",
                 "--scheduler", "tcp://127.0.0.1:1"]) == 2
    assert "both --cluster and --scheduler" in capsys.readouterr().err
    assert not out.exists()


def test_cluster_table_does_not_change_the_base_hash(tmp_path):
    a = plan_sweep(load_scenario(write(tmp_path)))
    f = tmp_path / "plain.toml"
    f.write_text(textwrap.dedent(BASE))
    assert plan_sweep(load_scenario(f)).base_hash == a.base_hash  # resumes on another machine


FAKE_SBATCH = """\
#!/usr/bin/env bash
# stands in for Slurm's sbatch: runs the job script here, in its own session
d=$(dirname "$0")
cp "$1" "$d/job-$$.sh"
setsid bash "$d/job-$$.sh" > "$d/job-$$.log" 2>&1 < /dev/null &
echo $! >> "$d/jobs"
echo "Submitted batch job $!"
"""
FAKE_SCANCEL = """\
#!/usr/bin/env bash
for j in "$@"; do kill -TERM -- "-$j" 2>/dev/null; done
exit 0
"""


def test_cluster_slurm_runs_the_sweep_on_submitted_jobs(tmp_path, monkeypatch):
    """--cluster slurm end to end, with sbatch/scancel standing in for Slurm: the submitted
    script starts two workers on loopback, they compute every case, the jobs are cancelled."""
    import os
    import signal

    from seamanip.studies.sweep import run_sweep

    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for name, text in (("sbatch", FAKE_SBATCH), ("scancel", FAKE_SCANCEL)):
        (bin_dir / name).write_text(text)
        (bin_dir / name).chmod(0o755)
    monkeypatch.setenv("PATH", f"{bin_dir}:{os.environ['PATH']}")
    f = write(tmp_path, "[sweep.cluster]\ncores = 2\nmemory_GiB = 1.0\njobs = 1\n"
              'interface = "lo"\n')
    plan = plan_sweep(load_scenario(f))
    try:
        rep = run_sweep(plan, tmp_path / "o", cluster="slurm")
        assert (rep["n_computed"], rep["n_failed"]) == (3, 0), rep
        script = next(bin_dir.glob("job-*.sh")).read_text()
        assert "#SBATCH --cpus-per-task=2" in script and "--nworkers 2" in script
        assert "tcp://127.0.0.1:" in script  # the real scheduler address, on loopback
    finally:
        jobs = (bin_dir / "jobs").read_text().split() if (bin_dir / "jobs").exists() else []
        for j in jobs:
            try:
                os.killpg(int(j), signal.SIGKILL)
            except ProcessLookupError:
                pass
    assert len(jobs) == 1
