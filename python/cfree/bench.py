"""Benchmark databases: running benchmark configs from Python, and reports with statistics.

A database is what ``cfree bench CONFIG --db out.db`` or :func:`run` writes: SQLite in
OMPL's Planner Arena schema, one row per run. :func:`run` runs a config on this process, on
worker processes or on a Ray cluster (the same runner as the CLI, in Rust); the rest of the
module reads a database back::

    cfree.bench.run("bench/configs/example.toml", "out.db", backend="processes", workers=2)

    import cfree.bench
    cfree.bench.summary("out.db")                        # one dict per (problem, planner)
    cfree.bench.report("out.db", html="report.html")     # plots + table, one offline page
    cfree.bench.report("out.db", png_dir="plots/")       # the same plots as PNG files

``cfree bench report out.db --html report.html --png plots/`` on the command line calls
:func:`report` (it runs ``python3 -m cfree.bench report``; set ``CFREE_PYTHON`` to choose the
interpreter).

What the report shows, per problem (an experiment of the database):

- the time of every run per planner config, as box plots on a log scale (an unsolved run
  counts at the time it ran, about its time limit, as Planner Arena draws it);
- the success rate against time: the fraction of runs solved within ``t`` (cumulative);
- the path length after simplification of the solved runs, and any other ``attributes``;
- a table: runs, success rate with its 95% Wilson interval, median time and median path
  length with 95% bootstrap intervals (percentile bootstrap of the median, ``boot``
  resamples from a seeded generator: the same database gives the same report).

Cost: reading the database is linear in its runs; the bootstrap is ``boot`` medians per
(problem, planner, attribute), about a millisecond each for 100 runs; drawing takes ~0.1 s a
figure. matplotlib is needed for the plots (``pip install matplotlib``), not for
:func:`summary`.
"""

from __future__ import annotations

import argparse
import base64
import html as _html
import io
import math
import re
import sqlite3
import sys
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Sequence

import numpy as np

#: The run columns the report describes by default, with their labels.
LABELS = {
    "time": "time (s)",
    "simplified_solution_length": "path length (simplified)",
    "solution_length": "path length",
    "graph_states": "graph states",
    "collision_checks": "collision checks",
    "iterations": "iterations",
    "nn_queries": "nn queries",
    "memory": "memory (MB)",
}


def runs(db: str) -> List[Dict[str, Any]]:
    """Every run of the database as a dict: the ``runs`` columns plus ``problem``,
    ``experiment`` (its id), ``timelimit`` and ``planner`` (the config's name without
    OMPL's ``geometric_`` prefix). Ordered by problem, planner and run id."""
    path = Path(db)
    if not path.is_file():
        raise FileNotFoundError(f"db: {db}: no such file")
    con = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    try:
        con.row_factory = sqlite3.Row
        try:
            rows = con.execute(
                "SELECT e.name AS problem, e.id AS experiment, e.timelimit AS timelimit, "
                "p.name AS planner, r.* FROM runs r "
                "JOIN experiments e ON r.experimentid = e.id "
                "JOIN plannerConfigs p ON r.plannerid = p.id "
                "ORDER BY e.id, p.id, r.id"
            ).fetchall()
        except sqlite3.DatabaseError as e:
            raise ValueError(f"db: {db}: not a benchmark database ({e})") from e
    finally:
        con.close()
    out = []
    for r in rows:
        d = dict(r)
        name = d["planner"] or ""
        d["planner"] = name[len("geometric_"):] if name.startswith("geometric_") else name
        out.append(d)
    return out


def _groups(rs: Sequence[Dict[str, Any]]) -> Dict[int, Dict[str, List[Dict[str, Any]]]]:
    """experiment id -> planner -> runs, in first-seen order."""
    g: Dict[int, Dict[str, List[Dict[str, Any]]]] = {}
    for r in rs:
        g.setdefault(r["experiment"], {}).setdefault(r["planner"], []).append(r)
    return g


def bootstrap_median(x: Sequence[float], boot: int = 2000, seed: int = 0,
                     level: float = 0.95) -> tuple:
    """The median of ``x`` and a percentile-bootstrap interval for it at ``level``:
    ``(median, low, high)``; NaNs where ``x`` is empty. Seeded: same input, same interval."""
    a = np.asarray([v for v in x if v is not None and math.isfinite(v)], dtype=float)
    if a.size == 0:
        return (math.nan, math.nan, math.nan)
    med = float(np.median(a))
    if a.size == 1:
        return (med, med, med)
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, a.size, size=(boot, a.size))
    meds = np.median(a[idx], axis=1)
    lo, hi = np.quantile(meds, [(1 - level) / 2, 1 - (1 - level) / 2])
    return (med, float(lo), float(hi))


def wilson(k: int, n: int, z: float = 1.959964) -> tuple:
    """The Wilson score interval of a proportion ``k / n`` (95% by default): (low, high)."""
    if n == 0:
        return (math.nan, math.nan)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    lo = 0.0 if k == 0 else max(0.0, c - h)
    hi = 1.0 if k == n else min(1.0, c + h)
    return (lo, hi)


def summary(db: str, boot: int = 2000, seed: int = 0) -> List[Dict[str, Any]]:
    """One dict per (problem, planner config): ``problem``, ``planner``, ``runs``,
    ``solved``, ``success`` (rate), ``success_ci`` (Wilson 95%), ``time_median`` and
    ``time_ci`` over all runs, ``length_median`` and ``length_ci`` over the solved runs
    (the simplified length where recorded, else the raw one)."""
    out = []
    for _, planners in _groups(runs(db)).items():
        for planner, rs in planners.items():
            n = len(rs)
            solved = [r for r in rs if r.get("solved")]
            t = bootstrap_median([r.get("time") for r in rs], boot, seed)
            lengths = [_length(r) for r in solved]
            ln = bootstrap_median(lengths, boot, seed)
            out.append({
                "problem": rs[0]["problem"],
                "planner": planner,
                "runs": n,
                "solved": len(solved),
                "success": len(solved) / n if n else math.nan,
                "success_ci": wilson(len(solved), n),
                "time_median": t[0],
                "time_ci": (t[1], t[2]),
                "length_median": ln[0],
                "length_ci": (ln[1], ln[2]),
            })
    return out


def _length(r: Dict[str, Any]) -> Optional[float]:
    v = r.get("simplified_solution_length")
    return v if v is not None else r.get("solution_length")


def _slug(s: str) -> str:
    return re.sub(r"[^A-Za-z0-9._-]+", "_", s).strip("_") or "problem"


def _figures(problem: str, planners: Dict[str, List[Dict[str, Any]]],
             attributes: Sequence[str]) -> List[tuple]:
    """(name, matplotlib figure) pairs for one problem."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    names = list(planners)
    figs = []
    # Time distributions, log scale.
    fig, ax = plt.subplots(figsize=(max(4.5, 1.1 * len(names) + 2), 3.6))
    data = [[max(r["time"], 1e-7) for r in planners[p] if r.get("time") is not None] for p in names]
    ax.boxplot(data, showfliers=True)
    ax.set_xticks(range(1, len(names) + 1), names, rotation=20, ha="right")
    ax.set_yscale("log")
    ax.set_ylabel("time (s), every run")
    ax.set_title(f"{problem}: time")
    fig.tight_layout()
    figs.append(("time", fig))
    # Success rate against time.
    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    limit = max((r.get("timelimit") or 0.0) for p in names for r in planners[p]) or None
    solved_times = [r["time"] for p in names for r in planners[p]
                    if r.get("solved") and r.get("time") is not None]
    t0 = max(min(solved_times), 1e-7) / 2 if solved_times else 1e-3
    for p in names:
        rs = planners[p]
        ts = np.sort([max(r["time"], 1e-7) for r in rs if r.get("solved") and r.get("time") is not None])
        if ts.size:
            xs = np.concatenate([[t0], ts, [limit if limit and limit > ts[-1] else ts[-1]]])
            ys = np.concatenate([[0], np.arange(1, ts.size + 1), [ts.size]]) / len(rs)
            ax.step(xs, ys, where="post", label=p)
        else:
            ax.plot([], [], label=f"{p} (none solved)")
    ax.set_xscale("log")
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("fraction solved")
    ax.set_title(f"{problem}: success against time")
    ax.legend(fontsize=8)
    fig.tight_layout()
    figs.append(("success", fig))
    # Other attributes over the solved runs.
    for a in attributes:
        if a == "time":
            continue
        vals = [[(r.get(a) if a not in ("simplified_solution_length",) else _length(r))
                 for r in planners[p] if r.get("solved")] for p in names]
        vals = [[v for v in vs if v is not None] for vs in vals]
        if not any(vals):
            continue
        fig, ax = plt.subplots(figsize=(max(4.5, 1.1 * len(names) + 2), 3.6))
        ax.boxplot([v if v else [math.nan] for v in vals])
        ax.set_xticks(range(1, len(names) + 1), names, rotation=20, ha="right")
        ax.set_ylabel(LABELS.get(a, a) + ", solved runs")
        ax.set_title(f"{problem}: {LABELS.get(a, a)}")
        fig.tight_layout()
        figs.append((a, fig))
    return figs


def _fmt(x: float, ci: tuple, unit: str = "") -> str:
    if not math.isfinite(x):
        return "–"
    return f"{x:.4g}{unit} [{ci[0]:.4g}, {ci[1]:.4g}]"


def report(db: str, html: Optional[str] = None, png_dir: Optional[str] = None,
           attributes: Iterable[str] = ("time", "simplified_solution_length", "graph_states"),
           boot: int = 2000, seed: int = 0) -> str:
    """Plots and a statistics table for every problem of the database.

    Writes one self-contained HTML page to ``html`` (images inline; it opens offline) and/or
    one PNG per figure to ``png_dir`` (``<problem>_<plot>.png``), and returns the page.
    ``attributes`` are run columns (see :data:`LABELS`) drawn as box plots over the solved
    runs; ``time`` is always drawn over every run, with the success-against-time curve.
    """
    import matplotlib.pyplot as plt

    attributes = list(attributes)
    rs = runs(db)
    if not rs:
        raise ValueError(f"db: {db}: the database holds no runs")
    unknown = [a for a in attributes if a not in rs[0]]
    if unknown:
        cols = ", ".join(k for k in rs[0] if k not in ("problem", "experiment", "planner"))
        raise ValueError(f"attributes: {unknown[0]!r} is not a run column (columns: {cols})")
    stats = {(s["problem"], s["planner"]): s for s in summary(db, boot, seed)}
    if png_dir is not None:
        Path(png_dir).mkdir(parents=True, exist_ok=True)
    groups = _groups(rs)
    names = [next(iter(p.values()))[0]["problem"] for p in groups.values()]
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'><title>cfree benchmark report</title>",
        "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}"
        "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:3px 8px;"
        "text-align:right}th{background:#eee}td:first-child{text-align:left}</style>",
        "</head><body>",
        f"<h1>Benchmark report: {_html.escape(Path(db).name)}</h1>",
        f"<p>{len(rs)} runs, {len(groups)} problems. Medians with 95% percentile-bootstrap "
        f"intervals ({boot} resamples, seed {seed}); success rates with 95% Wilson "
        "intervals. Time is over every run (an unsolved run counts at the time it ran), path "
        "length over the solved runs.</p>",
    ]
    for (eid, planners), problem in zip(groups.items(), names):
        label = problem if names.count(problem) == 1 else f"{problem} (experiment {eid})"
        parts.append(f"<h2>{_html.escape(label)}</h2>")
        parts.append("<table><tr><th>planner</th><th>runs</th><th>solved</th>"
                     "<th>success [95%]</th><th>median time, s [95%]</th>"
                     "<th>median length [95%]</th></tr>")
        for p in planners:
            s = stats[(problem, p)]
            lo, hi = s["success_ci"]
            parts.append(
                f"<tr><td>{_html.escape(p)}</td><td>{s['runs']}</td><td>{s['solved']}</td>"
                f"<td>{s['success']:.0%} [{lo:.0%}, {hi:.0%}]</td>"
                f"<td>{_fmt(s['time_median'], s['time_ci'])}</td>"
                f"<td>{_fmt(s['length_median'], s['length_ci'])}</td></tr>")
        parts.append("</table>")
        for kind, fig in _figures(label, planners, attributes):
            buf = io.BytesIO()
            fig.savefig(buf, format="png", dpi=90)
            if png_dir is not None:
                (Path(png_dir) / f"{_slug(label)}_{kind}.png").write_bytes(buf.getvalue())
            plt.close(fig)
            b64 = base64.b64encode(buf.getvalue()).decode("ascii")
            parts.append(f"<img alt='{_html.escape(label)}: {kind}' "
                         f"src='data:image/png;base64,{b64}'>")
    parts.append("</body></html>")
    page = "\n".join(parts)
    if html is not None:
        Path(html).write_text(page, encoding="utf-8")
    return page


BACKENDS = ("local", "processes", "ray")

#: Configs loaded in this process (a worker's), by path: each worker reads the scenes once.
_CONFIGS: Dict[str, Any] = {}


def _config(path: str) -> Any:
    from . import _cfree

    cfg = _CONFIGS.get(path)
    if cfg is None:
        cfg = _CONFIGS[path] = _cfree.BenchConfig(path)
    return cfg


def _run_job(config: str, problem: int, planner: int, seed: int) -> tuple:
    """One run in this process (a worker's): (row dict, elapsed seconds)."""
    import time

    t0 = time.perf_counter()
    row = _config(config).run(problem, planner, seed)
    return row, time.perf_counter() - t0


def run(config: str, db: str, backend: str = "local", workers: Optional[int] = None,
        address: Optional[str] = None, progress: Optional[bool] = None) -> Dict[str, Any]:
    """Runs a ``cfree bench`` config into the database ``db``, as ``cfree bench CONFIG --db DB``
    does: the runs the database lacks (so an interrupted benchmark resumes), each committed
    as it finishes, with the same rows (all but timings) whichever the backend.

    ``backend``:

    - ``"local"``: one run at a time in this process (the timings ``cfree bench`` gives);
    - ``"processes"``: ``workers`` processes on this machine (default: the CPU count);
    - ``"ray"``: one Ray task per (problem, planner config, seed) on the cluster at
      ``address`` (``ray.init(address=...)``; ``None``: a local Ray instance with ``workers``
      CPUs); the driver writes every row. The config and its scene files must be at the same
      path on every node, and cfree installed there.

    Parallel runs share the machine (caches, memory bandwidth, turbo): timings are disturbed,
    the function warns, and each experiment's ``cpuinfo`` records the worker count. Returns
    ``{"ran", "skipped", "unsolved", "errors", "workers", "first_error"}``.
    """
    import sys
    import warnings

    from . import _cfree

    if backend not in BACKENDS:
        raise ValueError(f"backend: {backend!r}: expected one of {', '.join(BACKENDS)}")
    if workers is not None and (not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers: {workers!r}: must be an integer >= 1")
    if address is not None and backend != "ray":
        raise ValueError(f"address: {address!r}: only the ray backend takes an address")
    config = str(Path(config).resolve())
    cfg = _config(config)
    for note in cfg.notes:
        print(f"note: {note}", file=sys.stderr)
    ray = None
    if backend == "local":
        if workers not in (None, 1):
            raise ValueError(f"workers: {workers}: the local backend runs one at a time "
                             "(use backend='processes')")
        workers = 1
    elif backend == "processes":
        import os

        workers = workers or os.cpu_count() or 1
    else:
        try:
            import ray  # type: ignore[import-not-found,no-redef]
        except ImportError as e:
            raise ImportError("backend='ray' needs Ray: pip install ray") from e
        if not ray.is_initialized():
            if address is None:
                ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
            else:
                ray.init(address=address, log_to_driver=False)
        workers = workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
    jobs, skipped = cfg.prepare(str(db), workers)
    if workers > 1:
        warnings.warn(f"cfree.bench.run: {workers} runs at once share the machine, so timings "
                      "are disturbed; the experiments record the worker count", stacklevel=2)
    stats = {"ran": 0, "skipped": skipped, "unsolved": 0, "errors": 0, "workers": workers,
             "first_error": None}
    show = sys.stderr.isatty() if progress is None else bool(progress)

    def record(job: tuple, row: Dict[str, Any], elapsed: float) -> None:
        p, c, seed, eid, pid = job
        err = row.pop("error", None)
        if err is not None:
            stats["errors"] += 1
            if stats["first_error"] is None:
                stats["first_error"] = (f"{cfg.problems[p]} / {cfg.planners[c]} / seed {seed}: "
                                        f"{err}")
        elif not row["solved"]:
            stats["unsolved"] += 1
        if _cfree.bench_record(str(db), [(eid, pid, row, elapsed)]):
            stats["ran"] += 1
        else:
            stats["skipped"] += 1
        if show:
            done = stats["ran"] + stats["skipped"] - skipped
            print(f"\r{done}/{len(jobs)} runs, {stats['unsolved']} unsolved, "
                  f"{stats['errors']} errors", end="", file=sys.stderr, flush=True)

    if backend == "local":
        for job in jobs:
            record(job, *_run_job(config, job[0], job[1], job[2]))
    elif backend == "processes":
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor, as_completed

        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as ex:
            futs = {ex.submit(_run_job, config, j[0], j[1], j[2]): j for j in jobs}
            try:
                for f in as_completed(futs):
                    record(futs[f], *f.result())
            except BaseException:
                ex.shutdown(wait=False, cancel_futures=True)
                raise
    else:
        remote = ray.remote(_run_job)
        refs = {remote.remote(config, j[0], j[1], j[2]): j for j in jobs}
        pending = list(refs)
        try:
            while pending:
                ready, pending = ray.wait(pending, num_returns=1)
                for r in ready:
                    record(refs[r], *ray.get(r))
        except BaseException:
            for r in pending:
                ray.cancel(r)
            raise
    if show:
        print(file=sys.stderr)
    return stats


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``python -m cfree.bench report DB [--html F] [--png DIR]`` (what ``cfree bench
    report`` runs). Exit status 0 done, 2 bad input."""
    ap = argparse.ArgumentParser(prog="cfree bench")
    sub = ap.add_subparsers(dest="cmd", required=True)
    rp = sub.add_parser("report", help="plots and statistics of a benchmark database")
    rp.add_argument("db")
    rp.add_argument("--html", help="write one self-contained HTML page")
    rp.add_argument("--png", metavar="DIR", help="write one PNG per figure into DIR")
    rp.add_argument("--attribute", action="append", dest="attributes",
                    help="a run column to draw (repeatable; default: time, path length, "
                         "graph states)")
    a = ap.parse_args(argv)
    if a.html is None and a.png is None:
        print("error: cfree bench report: give --html FILE and/or --png DIR", file=sys.stderr)
        return 2
    try:
        attrs = a.attributes or ["time", "simplified_solution_length", "graph_states"]
        report(a.db, html=a.html, png_dir=a.png, attributes=attrs)
    except (OSError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except ImportError as e:
        print(f"error: cfree bench report needs matplotlib ({e}): pip install matplotlib",
              file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
