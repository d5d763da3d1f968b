#!/usr/bin/env bash
# Side-by-side nearest-neighbour comparison in one script: cfree and kiddo (one process),
# OMPL's GNAT (C++, Debian libompl-dev), scipy cKDTree and pykdtree (Python), on the same
# datasets. Usage: bench/nn/run.sh [N list] [spaces]   e.g. bench/nn/run.sh 10000,100000 r3,r7,se2,se3
# Installs what it needs on a Debian machine (libompl-dev; numpy scipy pykdtree via pip).
set -euo pipefail
cd "$(dirname "$0")/../.."
NS=${1:-10000,100000}
SPACES=${2:-r3,r7,se2,se3}
# The RRT-like workload (N single inserts, each after a query) is skipped above this N.
export RRT_MAX=${RRT_MAX:-100000}
DATA=$(mktemp -d)
trap 'rm -rf "$DATA"' EXIT
if ! [ -f /usr/include/ompl-1.5/ompl/datastructures/NearestNeighborsGNAT.h ]; then
  apt-get install -y libompl-dev >/dev/null
fi
# Python side: the test venv (it has cfree installed) when present, else the system python.
PYTHON=${PYTHON:-$( [ -x target/py-venv/bin/python ] && echo target/py-venv/bin/python || echo python3 )}
"$PYTHON" -c "import scipy, pykdtree, pynanoflann" 2>/dev/null || "$PYTHON" -m pip install -q numpy scipy pykdtree pynanoflann
cargo build --release -q -p cfree-bench-nn
g++ -O3 -march=native -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 bench/nn/ompl_gnat.cpp -o "$DATA/ompl_gnat" -lompl
echo "# nearest-neighbour comparison — $(date -u +%Y-%m-%d), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
echo "# command: RRT_MAX=$RRT_MAX bench/nn/run.sh $NS $SPACES   (µs per query or per iteration; ratios: peer / cfree, > 1 means cfree is faster)"
echo
# One dataset at a time, cfree and its peers back to back, so that a slow spell of a shared
# machine hits both sides of a ratio alike.
for s in ${SPACES//,/ }; do
  for n in ${NS//,/ }; do
    ./target/release/nn-compare --n "$n" --spaces "$s" --rrt-max "$RRT_MAX" --dump "$DATA" | grep -v '^| space\|^|---' >> "$DATA/cfree.md"
    "$DATA/ompl_gnat" "$DATA" "$s-$n" >> "$DATA/ompl.md"
    "$PYTHON" bench/nn/py_compare.py "$DATA" "$s-$n" >> "$DATA/py.md"
  done
done
echo "| space | N | structure | RRT-like µs/iter | nearest after incremental µs | build ms | nearest µs | knn(10) µs | radius µs |"
echo "|---|---|---|---|---|---|---|---|---|"
cat "$DATA/cfree.md" "$DATA/ompl.md" "$DATA/py.md"
echo
echo "## ratios: OMPL GNAT / cfree GNAT, OMPL GNAT / cfree KdTree"
python3 - "$DATA" <<'PY'
import sys
d = sys.argv[1]
def rows(path):
    out = {}
    for line in open(path):
        c = [x.strip() for x in line.strip().strip('|').split('|')]
        if len(c) >= 9 and c[1].isdigit() and not any('×' in x for x in c):
            out[(c[0], c[1], c[2])] = [float(x) if x not in ('—', '') else None for x in c[3:9]]
    return out
ours, ompl = rows(f"{d}/cfree.md"), rows(f"{d}/ompl.md")
cols = ["RRT-like", "after incremental", "build", "nearest", "knn(10)", "radius"]
print("| space | N | peer / cfree | " + " | ".join(cols) + " |")
print("|---|---|---|" + "---|" * len(cols))
for (s, n, name), v in sorted(ompl.items()):
    for mine in ("cfree GNAT", "cfree KdTree"):
        m = ours.get((s, n, mine))
        if m:
            r = [f"{a / b:.2f}×" if a and b else "—" for a, b in zip(v, m)]
            print(f"| {s} | {n} | {name} / {mine} | " + " | ".join(r) + " |")
PY
