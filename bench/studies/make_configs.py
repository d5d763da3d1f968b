"""Writes the two studies' `cfree bench` configs (and the metric study's scene variants).

    python bench/studies/make_configs.py            # rng.toml, metric.toml, metric/*.toml
    cfree bench bench/studies/rng.toml --db rng.db  # then: python bench/studies/analyze.py rng.db

Study 1 (rng.toml), "does the RNG influence planner performance?": every engine of cfree
(lcg, minstd, mt19937, pcg64, xoshiro256++) drawing uniform samples, and the quasi-random
sequences (Halton, Sobol; scrambled by the seed and plain; Hammersley for PRM only, the one
planner here whose sample count is known in advance: its set has `max_iterations` points and
its first coordinate sweeps i/N, which would walk a tree across the space), × RRT-Connect,
RRT, PRM and EST (engines only: on these spaces EST draws its states in a box around a node
from the engine, as OMPL's valid-state sampler does, and uses the sampler only on spaces
without such a box, Dubins and Reeds–Shepp) × six scenes (the narrow passage at gap widths 0.11, 0.13 and 0.20, the maze,
the bug trap, the 3D rigid body) × SEEDS seeds.

Study 2 (metric.toml), "how should the SE(2)/SE(3) metric weights be chosen?": the rotation
weight c_r of cfree's d = sqrt(c_t·|Δp|² + c_r·Δθ²) (the scene's `weights = [c_t, c_r]`, so a
radian counts as sqrt(c_r) of translation) swept over WEIGHTS (c_t = 1) on four scenes, with
RRT-Connect and PRM. The weight is a property of the space, so each value is a scene variant
(`metric/<scene>_cr<w>.toml`); METRIC_SEEDS seeds (50 by default). Note that `range` (20% of the extent) and `resolution` (a
fraction of the extent) follow the metric: a larger c_r makes rotations count for more in
both.

Validation is discrete at each scene's resolution (the lecture's setting, and what OMPL
does); certified validation would add the same cost to every sampler.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
SCENES = HERE.parent.parent / "scenes"
SEEDS = int(os.environ.get("SEEDS", "100"))
METRIC_SEEDS = int(os.environ.get("METRIC_SEEDS", "50"))
TIME_LIMIT = float(os.environ.get("TIME_LIMIT", "5"))
ENGINES = ["lcg", "minstd", "mt19937", "pcg64", "xoshiro256pp"]
PLANNERS = [("RRTConnect", "rrtconnect"), ("RRT", "rrt"), ("PRM", "prm"), ("EST", "est")]
WEIGHTS = [0.05, 0.1, 0.25, 0.5, 1.0, 2.0]
HAMMERSLEY_N = 20000

RNG_PROBLEMS = [
    "../../scenes/narrow_passage.toml",
    "narrow_passage_0.13.toml",
    "narrow_passage_0.20.toml",
    "../../scenes/maze.toml",
    "../../scenes/bug_trap.toml",
    "../../scenes/rigid_3d.toml",
]
METRIC_SCENES = ["narrow_passage", "maze", "bug_trap", "rigid_3d"]


def samplers(planner: str):
    """(config-name suffix, TOML lines) of every sampler of study 1 for `planner`."""
    out = [(e, [f'sampler = "random"', f'rng = "{e}"']) for e in ENGINES]
    if planner == "est":
        return out  # EST draws near its nodes from the engine here (see the module doc)
    for s in ("halton", "sobol"):
        out.append((s, [f'sampler = "{s}"']))
        out.append((f"{s}-plain", [f'sampler = "{s}"', "deterministic = true"]))
    if planner == "prm":
        out.append(("hammersley", ['sampler = "hammersley"', f"max_iterations = {HAMMERSLEY_N}"]))
        out.append(("hammersley-plain", ['sampler = "hammersley"', "deterministic = true",
                                         f"max_iterations = {HAMMERSLEY_N}"]))
    return out


def header(name: str, description: str, seeds: int) -> list:
    return [
        f"# Written by bench/studies/make_configs.py (seeds {seeds}, TIME_LIMIT={TIME_LIMIT}); "
        "edit that script, not this file.",
        f'name = "{name}"',
        f'description = "{description}"',
        f"runs = {seeds}",
        "seed = 0",
        f"time_limit = {TIME_LIMIT}",
        "memory_limit = 2048",
        "",
    ]


def rng_config() -> str:
    lines = header("rng", "Study 1: does the RNG influence planner performance? Engines and "
                          "quasi-random sequences x planners x scenes.", SEEDS)
    for p in RNG_PROBLEMS:
        lines += ["[[problems]]", f'path = "{p}"', ""]
    for label, planner in PLANNERS:
        for suffix, keys in samplers(planner):
            lines += ["[[planners]]", f'name = "{label}_{suffix}"', f'planner = "{planner}"',
                      'validation = "discrete"', *keys, ""]
    return "\n".join(lines)


def metric_scene(scene: str, w: float) -> str:
    text = (SCENES / f"{scene}.toml").read_text()
    text = re.sub(r'^name = "([^"]+)"', lambda m: f'name = "{m.group(1)}_cr{w:g}"', text, count=1,
                  flags=re.M)
    if re.search(r"^weights\s*=", text, flags=re.M):
        text = re.sub(r"^weights\s*=.*$", f"weights = [1.0, {w!r}]", text, count=1, flags=re.M)
    else:
        text = re.sub(r"^(\[space\]\n(?:[^\[\n].*\n)*)", lambda m: m.group(1) + f"weights = [1.0, {w!r}]\n",
                      text, count=1, flags=re.M)
    # Scene-relative mesh paths stay valid from metric/.
    text = re.sub(r'(mesh\s*=\s*")(?!/)', r"\g<1>../../../scenes/", text)
    return text


def metric_config() -> str:
    lines = header("metric", "Study 2: the rotation weight c_r of the SE(2)/SE(3) metric, "
                             "swept with RRT-Connect and PRM.", METRIC_SEEDS)
    for s in METRIC_SCENES:
        for w in WEIGHTS:
            lines += ["[[problems]]", f'path = "metric/{s}_cr{w:g}.toml"', ""]
    for label, planner in PLANNERS[:1] + PLANNERS[2:3]:
        lines += ["[[planners]]", f'name = "{label}"', f'planner = "{planner}"',
                  'validation = "discrete"', ""]
    return "\n".join(lines)


def main() -> int:
    (HERE / "rng.toml").write_text(rng_config())
    (HERE / "metric").mkdir(exist_ok=True)
    for s in METRIC_SCENES:
        for w in WEIGHTS:
            (HERE / "metric" / f"{s}_cr{w:g}.toml").write_text(metric_scene(s, w))
    (HERE / "metric.toml").write_text(metric_config())
    print(f"wrote {HERE / 'rng.toml'}, {HERE / 'metric.toml'} and "
          f"{len(METRIC_SCENES) * len(WEIGHTS)} scenes in {HERE / 'metric'}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
