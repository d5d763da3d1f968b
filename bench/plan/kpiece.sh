#!/usr/bin/env bash
# KPIECE1 and LBKPIECE1, cfree against OMPL 1.5.2 (Debian libompl-dev, native C++ SAT checker)
# on the narrow passage and the maze, interleaved seed by seed (cfree, then OMPL, then BASE if
# given — another build's narrow_passage example, for before/after), so that every side of
# a seed sees the same machine. Prints per scene and planner the median time, iterations,
# vertices and checks, and the ratio OMPL / cfree of the medians and per seed.
# Usage: bench/plan/kpiece.sh [PLANNER ...]   (default: kpiece lbkpiece; SEEDS=20;
# SCENES="narrow_passage maze"; RANGE=x sets cfree's range — OMPL's own default for SE(2) is
# 0.2 × (√2 + π/2) = 0.597, cfree's 0.2 × its metric's extent = 0.423; BASE=path/to/example)
set -euo pipefail
cd "$(dirname "$0")/../.."
[ -f /usr/include/ompl-1.5/ompl/geometric/planners/kpiece/KPIECE1.h ] || apt-get install -y libompl-dev >/dev/null
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
g++ -O3 -march=native -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 bench/plan/ompl_narrow_passage.cpp -o "$TMP/ompl_np" -lompl
cargo build --release -q -p cfree --example narrow_passage
CFREE=${CARGO_TARGET_DIR:-target}/release/examples/narrow_passage
echo "# KPIECE family — $(date -u '+%Y-%m-%d %H:%M UTC'), ${SEEDS:-20} seeds, $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), load $(cut -d' ' -f1-3 /proc/loadavg)"
for scene in ${SCENES:-narrow_passage maze}; do
  for p in ${*:-kpiece lbkpiece}; do
    rm -f "$TMP"/*.txt
    for ((s = 0; s < ${SEEDS:-20}; s++)); do
      SCENE=scenes/$scene.toml SEED0=$s SEEDS=1 "$CFREE" "$p" 10 1 >> "$TMP/c.txt"
      ( [ "$scene" = narrow_passage ] || eval "$(python3 bench/plan/scene_env.py "scenes/$scene.toml")"
        SEED0=$s SEEDS=1 "$TMP/ompl_np" "$p" 10 1 >> "$TMP/o.txt" )
      if [ -n "${BASE:-}" ]; then SCENE=scenes/$scene.toml SEED0=$s SEEDS=1 "$BASE" "$p" 10 1 >> "$TMP/b.txt"; fi
    done
    python3 - "$scene" "$p" "$TMP" <<'PY'
import os, re, statistics as st, sys
scene, p, tmp = sys.argv[1:4]
def rows(f):
    out = []
    for line in open(f):
        g = lambda k: float(m.group(1)) if (m := re.search(r"([0-9.]+) " + k, line)) else float("nan")
        ms = float(re.search(r"median ([0-9.]+) ms", line).group(1))
        solved = re.search(r"\((\d+)/\d+ solved\)", line).group(1) == "1"
        out.append(dict(ms=ms, it=g("iterations"), v=g("vertices"), ch=g("checks"), ok=solved))
    return out
def show(name, r):
    med = lambda k: st.median(x[k] for x in r)
    print(f"  {name:>5}: median {med('ms'):8.2f} ms, {med('it'):8.0f} iterations, {med('v'):7.0f} vertices, "
          f"{med('ch'):9.0f} checks, {sum(x['ok'] for x in r)}/{len(r)} solved")
c, o = rows(f"{tmp}/c.txt"), rows(f"{tmp}/o.txt")
print(f"{scene} {p}:")
show("cfree", c)
show("OMPL", o)
b = rows(f"{tmp}/b.txt") if os.path.exists(f"{tmp}/b.txt") else None
if b:
    show("base", b)
ratio = st.median(x["ms"] for x in o) / st.median(x["ms"] for x in c)
per = st.median(y["ms"] / x["ms"] for x, y in zip(c, o))
print(f"  OMPL / cfree: {ratio:.2f}x (medians), {per:.2f}x (per seed, median)"
      + (f"; base / cfree {st.median(x['ms'] for x in b) / st.median(x['ms'] for x in c):.2f}x" if b else ""))
PY
  done
done
