"""`cfree.bench.run` (local, processes, ray backends) and `cfree.bench.report` / `summary`.

The backends must give the same rows as each other (all but the timings and memory) for the
same config, resume by skipping recorded runs, and record the worker count. The report is
checked for what it must show: one table row per (problem, planner) with the numbers
`summary` computes, one image per figure, PNG files named after the problems.
"""

import math
import os
import shutil
import sqlite3
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import cfree.bench as bench

ROOT = Path(__file__).resolve().parents[2]

CONFIG = """
name = "pyrun"
runs = 3
seed = 11
time_limit = 10.0

[[problems]]
path = "{root}/scenes/narrow_passage.toml"

[[problems]]
path = "{root}/scenes/maze.toml"

[[planners]]
name = "RRTConnect"
planner = "rrtconnect"
validation = "discrete"

[[planners]]
planner = "prm"
sampler = "halton"
validation = "discrete"
"""

# Columns that depend on the clock or the process, not on the seed.
UNTIMED = ("time", "memory")


def _config(tmp_path):
    cfg = tmp_path / "pyrun.toml"
    cfg.write_text(CONFIG.format(root=ROOT))
    return cfg


def _rows(db):
    """Every run as (problem, planner, columns without ids and timings), sorted."""
    c = sqlite3.connect(db)
    cols = [r[1] for r in c.execute("PRAGMA table_info(runs)")][3:]
    keep = [x for x in cols if x not in UNTIMED]
    sql = f"""SELECT e.name, p.name, {', '.join('r.' + x for x in keep)} FROM runs r
        JOIN experiments e ON e.id = r.experimentid JOIN plannerConfigs p ON p.id = r.plannerid
        ORDER BY e.name, p.name, r.seed"""
    return c.execute(sql).fetchall()


@pytest.fixture(scope="module")
def local_db(tmp_path_factory):
    d = tmp_path_factory.mktemp("benchrun")
    cfg = _config(d)
    db = d / "local.db"
    stats = bench.run(str(cfg), str(db), progress=False)
    return cfg, db, stats


def test_local_runs_every_job_and_resumes(local_db):
    cfg, db, stats = local_db
    assert stats["ran"] == 12 and stats["skipped"] == 0 and stats["errors"] == 0
    assert stats["workers"] == 1
    rows = _rows(db)
    assert len(rows) == 12
    assert all(r[3] == 1 for r in rows), "every run of these easy scenes is solved"  # solved
    again = bench.run(str(cfg), str(db), progress=False)
    assert again["ran"] == 0 and again["skipped"] == 12
    assert _rows(db) == rows
    cpu = sqlite3.connect(db).execute("SELECT cpuinfo FROM experiments").fetchall()
    assert all("1 benchmark worker" in c[0] for c in cpu)


def test_processes_give_the_local_rows_and_record_the_workers(local_db, tmp_path):
    cfg, db, _ = local_db
    out = tmp_path / "procs.db"
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        stats = bench.run(str(cfg), str(out), backend="processes", workers=2, progress=False)
    assert any("timings" in str(x.message) for x in w), "parallel runs must warn about timings"
    assert stats["ran"] == 12 and stats["workers"] == 2
    assert _rows(out) == _rows(db)
    cpu = sqlite3.connect(out).execute("SELECT cpuinfo FROM experiments").fetchall()
    assert all("2 benchmark workers" in c[0] for c in cpu)


def test_ray_gives_the_local_rows(local_db, tmp_path):
    ray = pytest.importorskip("ray", reason="Ray is not installed (pip install ray)")
    cfg, db, _ = local_db
    out = tmp_path / "ray.db"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            stats = bench.run(str(cfg), str(out), backend="ray", workers=2, progress=False)
    finally:
        ray.shutdown()
    assert stats["ran"] == 12 and stats["workers"] == 2
    assert _rows(out) == _rows(db)


def test_the_cli_writes_the_same_rows(local_db, tmp_path):
    exe = os.environ.get("CFREE_BIN") or shutil.which("cfree")
    target = os.environ.get("CARGO_TARGET_DIR")
    if exe is None and target and (Path(target) / "release" / "cfree").is_file():
        exe = str(Path(target) / "release" / "cfree")
    if exe is None and (ROOT / "target" / "release" / "cfree").is_file():
        exe = str(ROOT / "target" / "release" / "cfree")
    if exe is None:
        pytest.skip("no cfree binary (set CFREE_BIN or build: cargo build --release -p cfree-cli)")
    cfg, db, _ = local_db
    out = tmp_path / "cli.db"
    res = subprocess.run([exe, "bench", str(cfg), "--db", str(out)], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert _rows(out) == _rows(db)
    # And the CLI's report subcommand draws it with this Python.
    html = tmp_path / "cli.html"
    env = dict(os.environ, CFREE_PYTHON=sys.executable)
    res = subprocess.run([exe, "bench", "report", str(out), "--html", str(html)], capture_output=True,
                         text=True, env=env)
    assert res.returncode == 0, res.stderr
    assert html.read_text().count("<img") >= 6
    res = subprocess.run([exe, "bench", "report", str(tmp_path / "none.db"), "--html", str(html)],
                         capture_output=True, text=True, env=env)
    assert res.returncode == 2 and "none.db" in res.stderr
    res = subprocess.run([exe, "bench", "report", str(out), "--html", str(html)], capture_output=True,
                         text=True, env=dict(os.environ, CFREE_PYTHON="/nonexistent/python"))
    assert res.returncode == 2 and "CFREE_PYTHON" in res.stderr


def test_bad_arguments_are_named(local_db, tmp_path):
    cfg, _, _ = local_db
    with pytest.raises(ValueError, match="backend"):
        bench.run(str(cfg), str(tmp_path / "x.db"), backend="threads")
    with pytest.raises(ValueError, match="workers"):
        bench.run(str(cfg), str(tmp_path / "x.db"), backend="processes", workers=0)
    with pytest.raises(ValueError, match="workers"):
        bench.run(str(cfg), str(tmp_path / "x.db"), workers=2)
    with pytest.raises(ValueError, match="address"):
        bench.run(str(cfg), str(tmp_path / "x.db"), address="127.0.0.1:6379")
    bad = tmp_path / "bad.toml"
    bad.write_text(CONFIG.format(root=ROOT).replace('planner = "prm"', 'planner = "prn"'))
    with pytest.raises(ValueError, match=r"planners\[1\]\.planner"):
        bench.run(str(bad), str(tmp_path / "x.db"))


def test_summary_is_the_runs_statistics(local_db):
    _, db, _ = local_db
    s = bench.summary(str(db))
    assert [(x["problem"], x["planner"]) for x in s] == [
        ("narrow_passage", "RRTConnect"), ("narrow_passage", "PRM"), ("maze", "RRTConnect"), ("maze", "PRM")]
    runs = bench.runs(str(db))
    for x in s:
        mine = [r for r in runs if r["problem"] == x["problem"] and r["planner"] == x["planner"]]
        assert x["runs"] == 3 and x["solved"] == 3 and x["success"] == 1.0
        assert x["time_median"] == pytest.approx(float(np.median([r["time"] for r in mine])))
        lo, hi = x["time_ci"]
        assert lo <= x["time_median"] <= hi
        slo, shi = x["success_ci"]
        assert 0.0 < slo < 1.0 and shi == 1.0
    assert bench.summary(str(db)) == s, "the bootstrap is seeded"


def test_bootstrap_and_wilson_intervals():
    rng = np.random.default_rng(5)
    x = rng.lognormal(size=200)
    med, lo, hi = bench.bootstrap_median(x, boot=1000, seed=1)
    assert med == pytest.approx(float(np.median(x)))
    assert lo < med < hi
    # The interval of a median of 200 log-normal samples is narrow around the true median 1.
    assert 0.7 < lo and hi < 1.4
    assert bench.bootstrap_median([], boot=10)[0] != bench.bootstrap_median([], boot=10)[0]  # NaN
    assert bench.bootstrap_median([2.0]) == (2.0, 2.0, 2.0)
    lo, hi = bench.wilson(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-3) and hi == pytest.approx(0.7634, abs=1e-3)
    assert bench.wilson(0, 10)[0] == 0.0 and bench.wilson(10, 10)[1] == 1.0
    assert all(math.isnan(v) for v in bench.wilson(0, 0))


def test_report_draws_every_problem(local_db, tmp_path):
    pytest.importorskip("matplotlib")
    _, db, _ = local_db
    png = tmp_path / "png"
    page = bench.report(str(db), html=str(tmp_path / "r.html"), png_dir=str(png))
    assert (tmp_path / "r.html").read_text() == page
    assert page.count("<tr><td>") == 4
    # time, success, path length and graph states for each of the two problems
    assert page.count("<img") == 8
    names = sorted(p.name for p in png.iterdir())
    assert names == sorted(f"{prob}_{kind}.png" for prob in ("maze", "narrow_passage")
                           for kind in ("time", "success", "simplified_solution_length", "graph_states"))
    assert all((png / n).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" for n in names)
    s = {(x["problem"], x["planner"]): x for x in bench.summary(str(db))}
    assert f"{s[('maze', 'PRM')]['time_median']:.4g}" in page
    with pytest.raises(ValueError, match="not a run column"):
        bench.report(str(db), html=str(tmp_path / "x.html"), attributes=["time", "speed"])
    with pytest.raises(FileNotFoundError, match="nothere.db"):
        bench.report(str(tmp_path / "nothere.db"), html=str(tmp_path / "x.html"))
    assert bench.main(["report", str(db)]) == 2
    assert bench.main(["report", str(db), "--png", str(tmp_path / "p2")]) == 0
