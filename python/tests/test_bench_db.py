"""`cfree bench` databases as OMPL's and Planner Arena's Python code reads them.

The database comes from the `cfree` binary (CFREE_BIN, else the release build in
CARGO_TARGET_DIR or target/); without one these tests are skipped. Planner Arena's own loader
(`plannerarena`, in requirements-test.txt) opens the database; where it is not installed
that test is skipped.
"""

import os
import shutil
import sqlite3
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _cfree_bin():
    cands = [os.environ.get("CFREE_BIN")]
    target = os.environ.get("CARGO_TARGET_DIR")
    if target:
        cands.append(str(Path(target) / "release" / "cfree"))
    cands += [str(ROOT / "target" / "release" / "cfree"), shutil.which("cfree")]
    for c in cands:
        if c and Path(c).is_file() and os.access(c, os.X_OK):
            return c
    return None


CFREE = _cfree_bin()
pytestmark = pytest.mark.skipif(
    CFREE is None, reason="no cfree binary (set CFREE_BIN or build: cargo build --release -p cfree-cli)"
)

CONFIG = """
name = "pytest"
runs = 2
seed = 3
time_limit = 5.0
memory_limit = 1024

[[problems]]
path = "{root}/scenes/narrow_passage.toml"

[[problems]]
path = "{root}/scenes/bug_trap.toml"

[[planners]]
name = "RRTConnect_r0.2"
planner = "rrtconnect"
range = 0.2

[[planners]]
planner = "prm"
sampler = "halton"
"""

# The columns of OMPL's `experiments` table, in the order its statistics script creates them.
OMPL_EXPERIMENTS = ["id", "name", "totaltime", "timelimit", "memorylimit", "runcount",
                    "version", "hostname", "cpuinfo", "date", "seed", "setup"]


@pytest.fixture(scope="module")
def db(tmp_path_factory):
    d = tmp_path_factory.mktemp("bench")
    cfg = d / "pytest.toml"
    cfg.write_text(CONFIG.format(root=ROOT))
    out = d / "out.db"
    logs = d / "logs"
    res = subprocess.run([CFREE, "bench", str(cfg), "--db", str(out), "--log", str(logs)],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert "pytest: 8 runs" in res.stdout, res.stdout
    return out


def _runs(db):
    """Every run with its problem and planner names, without ids, in a fixed order."""
    c = sqlite3.connect(db)
    cols = [r[1] for r in c.execute("PRAGMA table_info(runs)")][3:]
    sql = f"""SELECT e.name, p.name, {', '.join('r.' + x for x in cols)} FROM runs r
        JOIN experiments e ON e.id = r.experimentid JOIN plannerConfigs p ON p.id = r.plannerid
        ORDER BY e.name, p.name, r.seed"""
    return cols, c.execute(sql).fetchall()


def _experiments(db):
    c = sqlite3.connect(db)
    return c.execute("""SELECT name, totaltime, timelimit, memorylimit, runcount, version, hostname,
        cpuinfo, date, seed, setup, benchmark FROM experiments ORDER BY name""").fetchall()


def _cols(c, table):
    return [(r[1], r[2]) for r in c.execute(f"PRAGMA table_info({table})")]


def test_the_schema_is_the_one_ompls_statistics_script_writes(db):
    c = sqlite3.connect(db)
    tables = {r[0] for r in c.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    assert {"experiments", "plannerConfigs", "enums", "runs", "progress"} <= tables
    assert [n for n, _ in _cols(c, "experiments")][:12] == OMPL_EXPERIMENTS
    assert [n for n, _ in _cols(c, "plannerConfigs")] == ["id", "name", "settings"]
    assert [n for n, _ in _cols(c, "enums")] == ["name", "value", "description"]
    runs = dict(_cols(c, "runs"))
    assert list(runs)[:3] == ["id", "experimentid", "plannerid"]
    # The types OMPL's plotStatistics dispatches on.
    assert runs["time"] == "REAL" and runs["status"] == "ENUM" and runs["solved"] == "BOOLEAN"
    assert runs["graph_states"] == "INTEGER" and runs["solution_length"] == "REAL"
    assert [n for n, _ in _cols(c, "progress")][:2] == ["runid", "time"]
    statuses = dict(c.execute("SELECT value, description FROM enums WHERE name = 'status'"))
    assert statuses[4] == "Timeout" and statuses[6] == "Exact solution" and statuses[7] == "Crash"
    assert c.execute("SELECT COUNT(*) FROM runs").fetchone()[0] == 8
    names = [r[0] for r in c.execute("SELECT name FROM plannerConfigs ORDER BY id")]
    assert names == ["geometric_RRTConnect_r0.2", "geometric_PRM"]
    # Every run is valid for OMPL's status enum and agrees with `solved`.
    bad = c.execute("SELECT COUNT(*) FROM runs WHERE (status = 6) != (solved = 1) OR status NOT BETWEEN 0 AND 9")
    assert bad.fetchone()[0] == 0


def test_ompls_views_compute_on_it(db):
    """The query behind OMPL's `bestPlannerConfigs` view (computeViews, no simplification_time)."""
    c = sqlite3.connect(db)
    s0 = """SELECT plannerid, plannerConfigs.name AS plannerName, experimentid, solved, time AS total_time
        FROM plannerConfigs INNER JOIN experiments INNER JOIN runs
        ON plannerConfigs.id=runs.plannerid AND experiments.id=runs.experimentid"""
    s1 = f"""SELECT plannerid, plannerName, experimentid, AVG(solved) AS avg_solved,
        AVG(total_time) AS avg_total_time FROM ({s0}) GROUP BY plannerid, experimentid"""
    rows = c.execute(s1).fetchall()
    assert len(rows) == 4
    assert all(0.0 <= r[3] <= 1.0 and r[4] > 0.0 for r in rows)


def test_ompls_statistics_script_reads_the_logs_into_the_same_rows(db, tmp_path):
    tools = pytest.importorskip("ompl.tools", reason="OMPL's Python package is not installed")
    logs = sorted(str(p) for p in (db.parent / "logs").glob("*.log"))
    assert [Path(p).name for p in logs] == ["pytest.bug_trap.log", "pytest.narrow_passage.log"]
    ompl_db = tmp_path / "from_logs.db"
    tools.readBenchmarkLog(str(ompl_db), logs, False)
    cols, ours = _runs(db)
    ompl_cols, theirs = _runs(ompl_db)
    assert ompl_cols == cols
    assert len(ours) == 8
    assert theirs == ours
    assert _experiments(ompl_db) == _experiments(db)


def test_planner_arena_loads_it(db):
    database = pytest.importorskip(
        "plannerarena.database", reason="Planner Arena is not installed (pip install plannerarena)"
    )
    data = database.load_database(str(db))
    assert data["problem_names"] == ["narrow_passage", "bug_trap"]
    assert data["runs"].height == 8
    for attr in ["time", "status", "solved", "solution length", "graph states", "iterations", "collision checks"]:
        assert attr in data["attributes"], data["attributes"]
    assert data["parameters"] == ["benchmark"]
    assert sorted(data["planner_configs"]["planner"].cast(str).to_list()) == ["PRM", "RRTConnect_r0.2"]
    assert set(data["runs"]["experiment"].to_list()) == {"narrow_passage", "bug_trap"}
