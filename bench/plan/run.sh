#!/usr/bin/env bash
# Every planner on the lecture's narrow-passage scene: cfree and OMPL 1.5.2 (Debian
# libompl-dev, native C++ checker), SEEDS (20) seeds each, back to back per planner, with the ratio
# of median times (first-solution planners) or the path lengths after the same time
# (RRT*, PRM*).
# Usage: bench/plan/run.sh [PLANNER ...]   (default: all seven; OPT_TIME=1 for the optimal ones;
# REPS=3: each seed's fastest of 3 runs on both sides, against this shared machine's CPU steal;
# SEEDS=20 seeds on both sides: RRT-Connect's iteration counts run from a few hundred to 60k+
# on this scene, so a 20-seed median moves by 2x from one set of seeds to the next — use 100+
# for a ratio that holds)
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
