#!/usr/bin/env bash
# Control-based RRT / EST on the kinodynamic car scene: cfree (`kino_car` example) and OMPL
# 1.5.2's ompl::control (Debian libompl-dev, ODEBasicSolver = Boost odeint RK4 at 0.02 s,
# the same scene, controls, durations and goal region), 20 seeds each, back to back, ROUNDS
# times alternating; prints every line and the ratio of median times per round.
# Usage: bench/kino/run.sh [PLANNER ...]   (default: rrt est; K="1 4" controls per expansion)
# sst: both run SST_TIME seconds a seed (default 2, k = 1 only: OMPL's SST samples one control);
# the ratio printed is of the median time to the first solution, the costs are printed per side.
set -euo pipefail
cd "$(dirname "$0")/../.."
[ -f /usr/include/ompl-1.5/ompl/control/planners/rrt/RRT.h ] || apt-get install -y libompl-dev >/dev/null
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
g++ -O3 -march=native -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 bench/kino/ompl_kino_car.cpp -o "$TMP/ompl_kc" -lompl
cargo build --release -q -p cfree --example kino_car
echo "# kinodynamic car — $(date -u +%Y-%m-%d), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
for p in ${*:-rrt est}; do
  ks=${K:-1 4}; limit=10
  if [ "$p" = sst ]; then ks=1; limit=${SST_TIME:-2}; fi
  for k in $ks; do
    for round in $(seq "${ROUNDS:-2}"); do
      C=$("${CARGO_TARGET_DIR:-target}"/release/examples/kino_car "$p" "$limit" "$k")
      O=$("$TMP/ompl_kc" "$p" "$limit" "$k")
      echo "$C"
      echo "$O"
      python3 -c "import re,sys; m=lambda s: float(re.search(r'median (?:first solution )?([0-9.]+)', s).group(1)); print(f'  {sys.argv[3]} k={sys.argv[4]}: OMPL / cfree median time {m(sys.argv[2]) / m(sys.argv[1]):.2f}x')" "$C" "$O" "$p" "$k"
    done
  done
done
