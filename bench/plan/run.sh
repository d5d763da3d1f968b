#!/usr/bin/env bash
# Every planner on the lecture's narrow-passage scene: cfree and OMPL 1.5.2 (Debian
# libompl-dev, native C++ checker), SEEDS (20) seeds each, back to back per planner, with the ratio
# of median times (first-solution planners) or the path lengths after the same time
# (RRT*, PRM*).
# Usage: bench/plan/run.sh [PLANNER ...]   (default: all seven; OPT_TIME=1 for the optimal ones;
# REPS=3: each seed's fastest of 3 runs on both sides, against this shared machine's CPU steal;
# SEEDS=20 seeds on both sides: RRT-Connect's iteration counts run from a few hundred to 60k+
# on this scene, so a 20-seed median moves by 2x from one set of seeds to the next — use 100+
# for a ratio that holds; CHUNK=10 interleaves the two sides ten seeds at a time and gives the
# ratio of the medians of all seeds' times, so that both sides see the same machine — this shared
# VM's speed drifts by 2x within minutes, more than one side's run takes)
set -euo pipefail
cd "$(dirname "$0")/../.."
[ -f /usr/include/ompl-1.5/ompl/geometric/planners/rrt/RRTConnect.h ] || apt-get install -y libompl-dev >/dev/null
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
g++ -O3 -march=native -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 bench/plan/ompl_narrow_passage.cpp -o "$TMP/ompl_np" -lompl
cargo build --release -q -p cfree --example narrow_passage
echo "# narrow passage — $(date -u +%Y-%m-%d), ${SEEDS:-20} seeds, ${REPS:-3} reps per seed (fastest kept), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
PLANNERS=${*:-rrtconnect rrt est prm lazyprm rrtstar prmstar}
for p in $PLANNERS; do
  limit=10
  case $p in *star) limit=${OPT_TIME:-1} ;; esac
  reps=${REPS:-3}
  case $p in *star) reps=1 ;; esac
  if [ -n "${CHUNK:-}" ] && [[ $p != *star ]]; then
    n=${SEEDS:-20}
    rm -f "$TMP/c.txt" "$TMP/o.txt"
    for ((s = 0; s < n; s += CHUNK)); do
      k=$((n - s < CHUNK ? n - s : CHUNK))
      SEED0=$s SEEDS=$k TIMES="$TMP/c.txt" ./target/release/examples/narrow_passage "$p" "$limit" "$reps" >/dev/null
      SEED0=$s SEEDS=$k TIMES="$TMP/o.txt" "$TMP/ompl_np" "$p" "$limit" "$reps" >/dev/null
    done
    python3 - "$TMP/c.txt" "$TMP/o.txt" "$p" "$CHUNK" <<'PY'
import statistics, sys
c, o = ([float(x) for x in open(f)] for f in sys.argv[1:3])
mc, mo = statistics.median(c), statistics.median(o)
# Also the median of the per-seed ratios: both sides ran that seed moments apart.
per_seed = statistics.median(y / x for x, y in zip(c, o))
print(f"  {sys.argv[3]}: interleaved {sys.argv[4]} seeds at a time, {len(c)} seeds: cfree median {mc:.2f} ms, "
      f"OMPL median {mo:.2f} ms, ratio OMPL / cfree {mo / mc:.2f}x (per seed, median {per_seed:.2f}x)")
PY
    continue
  fi
  C=$(./target/release/examples/narrow_passage "$p" "$limit" "$reps")
  O=$("$TMP/ompl_np" "$p" "$limit" "$reps")
  echo "$C"
  echo "$O"
  python3 - "$C" "$O" "$p" <<'PY'
import re, sys
c, o, p = sys.argv[1], sys.argv[2], sys.argv[3]
num = lambda key, s: float(re.search(key + r" ([0-9.]+)", s).group(1))
vert = lambda s: int(re.search(r"([0-9]+) vertices", s).group(1))
if p.endswith("star"):
    print(f"  {p}: same time limit; path length cfree {num('length', c):.3f} vs OMPL {num('length', o):.3f}, "
          f"vertices {vert(c)} vs {vert(o)}")
else:
    print(f"  {p}: ratio OMPL / cfree (median time): {num('median', o) / num('median', c):.2f}x")
PY
done
