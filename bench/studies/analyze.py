"""The two studies' statistics and plots, from their `cfree bench` databases.

    python bench/studies/analyze.py rng rng.db --out bench/results/study-rng
    python bench/studies/analyze.py metric metric.db --out bench/results/study-metric

Writes `<out>/tables.md` (one table per scene and planner) and `<out>/*.png`, and prints the
tables. For each group (a scene and a planner) every variant (a sampler, or a metric weight)
is compared with the reference (uniform samples from pcg64, or the default weight c_r = 0.25):

- work: the collision checks of every run (deterministic given the seed, so the comparison
  holds on a loaded machine, where times do not), and the time of every run; an unsolved
  run counts at the work and time it spent (its limit), so failures are the largest values;
- Mann–Whitney U (two-sided) against the reference, p-values Holm-corrected over every
  comparison of the study (each of the two measures a family of its own);
- effect: the ratio of medians to the reference's, with a 95% bootstrap interval;
- success: solved runs, with Fisher's exact test against the reference (Holm-corrected).

Needs numpy, scipy and matplotlib. Cost: seconds for 20,000 runs.
"""

from __future__ import annotations

import argparse
import math
import re
import sqlite3
import sys
from pathlib import Path

import numpy as np

ALPHA = 0.05


def load(db: str):
    c = sqlite3.connect(db)
    rows = c.execute(
        """SELECT e.name, p.name, r.seed, r.solved, r.time, r.collision_checks, r.graph_states,
        r.iterations FROM runs r JOIN experiments e ON e.id = r.experimentid
        JOIN plannerConfigs p ON p.id = r.plannerid"""
    ).fetchall()
    return rows


def holm(ps):
    """Holm–Bonferroni adjusted p-values, in the input's order."""
    ps = np.asarray(ps, dtype=float)
    order = np.argsort(ps)
    m = len(ps)
    adj = np.empty(m)
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * ps[i]))
        adj[i] = running
    return adj


def ratio_ci(a, b, boot=2000, seed=0):
    """median(a) / median(b) and a percentile-bootstrap 95% interval."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    r = float(np.median(a) / np.median(b))
    rng = np.random.default_rng(seed)
    ra = np.median(a[rng.integers(0, a.size, (boot, a.size))], axis=1)
    rb = np.median(b[rng.integers(0, b.size, (boot, b.size))], axis=1)
    lo, hi = np.quantile(ra / rb, [0.025, 0.975])
    return r, float(lo), float(hi)


def groups(rows, study):
    """{(scene, planner): {variant: [runs]}} with runs as dicts."""
    out = {}
    for scene, planner, seed, solved, t, checks, states, its in rows:
        planner = planner.removeprefix("geometric_")
        if study == "rng":
            base, _, variant = planner.partition("_")
            key = (scene, base)
        else:
            m = re.match(r"(.*)_cr([0-9.eE+-]+)$", scene)
            if not m:
                continue
            key, variant = (m.group(1), planner), float(m.group(2))
        out.setdefault(key, {}).setdefault(variant, []).append(
            {"seed": seed, "solved": bool(solved), "time": t, "checks": checks or 0,
             "states": states or 0, "iterations": its or 0})
    return out


def analyse(rows, study, reference):
    from scipy.stats import fisher_exact, mannwhitneyu

    g = groups(rows, study)
    tests = []  # (group, variant, measure, p)
    table = {}
    for key, variants in sorted(g.items(), key=lambda kv: str(kv[0])):
        if reference not in variants:
            continue
        ref = variants[reference]
        for v, rs in sorted(variants.items(), key=lambda kv: (kv[0] != reference, str(kv[0]))):
            row = {"runs": len(rs), "solved": sum(r["solved"] for r in rs)}
            for m in ("checks", "time"):
                x = [r[m] for r in rs]
                y = [r[m] for r in ref]
                row[m] = ratio_ci(x, y)
                row[m + "_median"] = float(np.median(x))
                if v != reference:
                    if len(set(x)) == 1 and len(set(y)) == 1 and x[0] == y[0]:
                        p = 1.0
                    else:
                        p = float(mannwhitneyu(x, y, alternative="two-sided").pvalue)
                    tests.append((key, v, m, p))
            if v != reference:
                k1, k2 = row["solved"], sum(r["solved"] for r in ref)
                _, p = fisher_exact([[k1, len(rs) - k1], [k2, len(ref) - k2]])
                tests.append((key, v, "solved", float(p)))
            table.setdefault(key, {})[v] = row
    for measure in ("checks", "time", "solved"):
        idx = [i for i, t in enumerate(tests) if t[2] == measure]
        if idx:
            adj = holm([tests[i][3] for i in idx])
            for i, a in zip(idx, adj):
                key, v, m, _ = tests[i]
                table[key][v][m + "_p"] = float(a)
    return table, g


def fmt_p(p):
    if p is None:
        return "ref."
    return "<1e-4" if p < 1e-4 else f"{p:.3g}"


def markdown(table, study, reference):
    lines = []
    for key, vs in table.items():
        scene, planner = key
        lines.append(f"\n#### {scene}, {planner}\n")
        head = "sampler" if study == "rng" else "c_r"
        lines.append(f"| {head} | solved | median checks | checks ÷ ref. [95%] | p (checks) | "
                     "median time, ms | time ÷ ref. [95%] | p (time) | p (solved) |")
        lines.append("|---|---|---|---|---|---|---|---|---|")
        for v, r in vs.items():
            mark = lambda m: "**" if r.get(m + "_p", 1.0) < ALPHA else ""  # noqa: E731
            c, t = r["checks"], r["time"]
            lines.append(
                f"| {v}{' (ref.)' if v == reference else ''} | {r['solved']}/{r['runs']} | "
                f"{r['checks_median']:.0f} | {mark('checks')}{c[0]:.2f} [{c[1]:.2f}, {c[2]:.2f}]"
                f"{mark('checks')} | {fmt_p(r.get('checks_p'))} | {1e3 * r['time_median']:.2f} | "
                f"{mark('time')}{t[0]:.2f} [{t[1]:.2f}, {t[2]:.2f}]{mark('time')} | "
                f"{fmt_p(r.get('time_p'))} | {fmt_p(r.get('solved_p'))} |")
    return "\n".join(lines)


def plots(g, study, reference, out: Path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scenes = sorted({k[0] for k in g})
    planners = sorted({k[1] for k in g})
    for planner in planners:
        fig, axes = plt.subplots(1, len(scenes), figsize=(3.2 * len(scenes), 3.8), squeeze=False)
        for ax, scene in zip(axes[0], scenes):
            vs = g.get((scene, planner))
            if not vs:
                ax.set_visible(False)
                continue
            names = sorted(vs, key=lambda v: (str(v) if study == "rng" else float(v)))
            data = [[max(r["checks"], 1) for r in vs[n]] for n in names]
            ax.boxplot(data, showfliers=False)
            ax.set_xticks(range(1, len(names) + 1), [str(n) for n in names], rotation=60,
                          ha="right", fontsize=7)
            ax.set_yscale("log")
            ax.set_title(scene, fontsize=9)
            ok = [sum(r["solved"] for r in vs[n]) / len(vs[n]) for n in names]
            for i, s in enumerate(ok):
                if s < 1:
                    ax.annotate(f"{s:.0%}", (i + 1, 1), xycoords=("data", "axes fraction"),
                                ha="center", va="top", fontsize=6, color="red")
        axes[0][0].set_ylabel("collision checks per run")
        fig.suptitle(f"{planner}: work per run ({'sampler' if study == 'rng' else 'c_r'}; "
                     "red: success rate where < 100%)", fontsize=10)
        fig.tight_layout()
        fig.savefig(out / f"{planner}.png", dpi=80)
        plt.close(fig)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("study", choices=["rng", "metric"])
    ap.add_argument("db")
    ap.add_argument("--out", required=True)
    a = ap.parse_args(argv)
    reference = "pcg64" if a.study == "rng" else 0.25
    rows = load(a.db)
    if not rows:
        print(f"error: {a.db}: no runs", file=sys.stderr)
        return 2
    table, g = analyse(rows, a.study, reference)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    md = markdown(table, a.study, reference)
    (out / "tables.md").write_text(
        f"Runs: {len(rows)}. Bold: Holm-corrected p < {ALPHA} (Mann–Whitney U, two-sided).\n"
        + md + "\n")
    plots(g, a.study, reference, out)
    print(md)
    return 0


if __name__ == "__main__":
    sys.exit(main())
