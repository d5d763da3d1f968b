#!/usr/bin/env bash
# RRT-Connect on the lecture's narrow-passage scene: cfree and OMPL 1.5.2 (Debian
# libompl-dev, native C++ checker), 20 seeds each, back to back, with the ratio.
# Usage: bench/plan/run.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
[ -f /usr/include/ompl-1.5/ompl/geometric/planners/rrt/RRTConnect.h ] || apt-get install -y libompl-dev >/dev/null
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
g++ -O3 -march=native -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 bench/plan/ompl_narrow_passage.cpp -o "$TMP/ompl_np" -lompl
cargo build --release -q -p cfree --example narrow_passage
echo "# narrow passage — $(date -u +%Y-%m-%d), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
C=$(./target/release/examples/narrow_passage)
O=$("$TMP/ompl_np")
echo "$C"
echo "$O"
python3 - "$C" "$O" <<'PY'
import re, sys
c = float(re.search(r"median ([0-9.]+) ms", sys.argv[1]).group(1))
o = float(re.search(r"median ([0-9.]+) ms", sys.argv[2]).group(1))
print(f"ratio OMPL / cfree (median time): {o / c:.2f}x")
PY
