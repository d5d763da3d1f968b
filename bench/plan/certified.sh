#!/usr/bin/env bash
# Issue #21's side-by-side: on the narrow passage, cfree RRT-Connect with certified and with
# discrete validation against OMPL 1.5.2's RRT-Connect (discrete, resolution 0.01, native C++
# checker), SEEDS (100) seeds, interleaved CHUNK (10) seeds at a time so that all three see
# the same machine; then every returned path re-checked by an exact oracle
# (bench/plan/penetrations.py), raw and after each side's simplification.
# Usage: bench/plan/certified.sh   (PLANNER=rrtconnect, SEEDS=100, CHUNK=10, LIMIT=10)
set -euo pipefail
cd "$(dirname "$0")/../.."
[ -f /usr/include/ompl-1.5/ompl/geometric/planners/rrt/RRTConnect.h ] || apt-get install -y libompl-dev >/dev/null
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
g++ -O3 -march=native -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 bench/plan/ompl_narrow_passage.cpp -o "$TMP/ompl_np" -lompl
cargo build --release -q -p cfree --example narrow_passage
EX=${CARGO_TARGET_DIR:-target}/release/examples/narrow_passage
# numpy for the oracle: the test venv's Python (scripts/test.sh makes it) unless PYTHON says.
PY=${PYTHON:-$( [ -x target/py-venv/bin/python ] && echo target/py-venv/bin/python || echo python3 )}
P=${PLANNER:-rrtconnect}
N=${SEEDS:-100}
C=${CHUNK:-10}
L=${LIMIT:-10}
echo "# narrow passage, $P — $(date -u +%Y-%m-%d), $N seeds, $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
for simp in 0 1; do
  for ((s = 0; s < N; s += C)); do
    k=$((N - s < C ? N - s : C))
    for v in certified discrete; do
      SIMPLIFY=$simp SEED0=$s SEEDS=$k VALIDATION=$v TIMES="$TMP/t-$v-$simp" PATHS="$TMP/p-$v-$simp" "$EX" "$P" "$L" >"$TMP/o-$v-$simp-$s"
    done
    SIMPLIFY=$simp SEED0=$s SEEDS=$k TIMES="$TMP/t-ompl-$simp" PATHS="$TMP/p-ompl-$simp" "$TMP/ompl_np" "$P" "$L" >/dev/null
  done
done
python3 - "$TMP" "$N" <<'PY'
import statistics, sys, glob, re
tmp, n = sys.argv[1], int(sys.argv[2])
t = lambda f: [float(x) for x in open(f)]
for simp in ("0", "1"):
    c, d, o = (t(f"{tmp}/t-{v}-{simp}") for v in ("certified", "discrete", "ompl"))
    mc, md, mo = (statistics.median(x) for x in (c, d, o))
    checks = {}
    for v in ("certified", "discrete"):
        vals = [float(re.search(r"([0-9]+) checks", open(f).read()).group(1)) for f in glob.glob(f"{tmp}/o-{v}-{simp}-*")]
        checks[v] = statistics.median(vals)
    label = "simplified (time includes cfree's shortcutting; OMPL's simplification untimed)" if simp == "1" else "raw paths"
    print(f"{label}: median time cfree certified {mc:.2f} ms, cfree discrete {md:.2f} ms, OMPL {mo:.2f} ms; "
          f"OMPL / cfree certified {mo / mc:.1f}x, OMPL / cfree discrete {mo / md:.1f}x; "
          f"median of the chunk medians of checks (states or clearance queries) per plan: certified {checks['certified']:.0f}, discrete {checks['discrete']:.0f}")
PY
for simp in 0 1; do
  for v in certified discrete ompl; do
    "$PY" bench/plan/penetrations.py "$TMP/p-$v-$simp" "$v, $([ $simp = 1 ] && echo simplified || echo raw)"
  done
done
