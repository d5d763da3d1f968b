#!/usr/bin/env bash
# cfree against OMPL 1.5.2 + FCL on OMPL.app problem files: RRT-Connect, SEEDS (10) seeds,
# TIME (30) s a run, no simplification, on each .cfg given (any OMPL.app problem: its
# meshes are read by Assimp on the OMPL side, by cfree's COLLADA reader on the other).
# Prints, a problem a line: solved counts, median solve times (an unsolved run counts as
# infinitely slow) and the ratio OMPL / cfree. VALIDATION=discrete runs cfree with OMPL's
# discrete motion checks instead of its certified default.
# Needs: apt-get install -y libompl-dev libfcl-dev libassimp-dev.
# Usage: bench/omplapp/run.sh PROBLEM.cfg [PROBLEM.cfg ...]
# Cost: up to 2 × SEEDS × TIME seconds a problem, plus one C++ build (about 2 minutes).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
SEEDS=${SEEDS:-10}
TIME=${TIME:-30}
for h in /usr/include/ompl-1.5/ompl/geometric/planners/rrt/RRTConnect.h /usr/include/fcl/fcl.h /usr/include/assimp/Importer.hpp; do
  [ -f "$h" ] || { echo "missing $h: apt-get install -y libompl-dev libfcl-dev libassimp-dev" >&2; exit 2; }
done
BIN="${CARGO_TARGET_DIR:-$ROOT/target}/ompl_cfg"
if [ ! -x "$BIN" ] || [ "$ROOT/bench/omplapp/ompl_cfg.cpp" -nt "$BIN" ]; then
  mkdir -p "$(dirname "$BIN")"
  g++ -O3 -march=native -std=c++17 -I/usr/include/ompl-1.5 -I/usr/include/eigen3 \
    "$ROOT/bench/omplapp/ompl_cfg.cpp" -o "$BIN" -lompl -lfcl -lassimp -lccd
fi
(cd "$ROOT" && cargo build --release -q -p cfree-cli)
CFREE="${CARGO_TARGET_DIR:-$ROOT/target}/release/cfree"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
echo "# RRT-Connect, $SEEDS seeds, ${TIME}s, $(date -u +%Y-%m-%d), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
for cfg in "$@"; do
  "$BIN" "$cfg" "$TIME" "$SEEDS" 2>/dev/null | grep '^seed' > "$TMP/ompl.txt" || true
  : > "$TMP/cfree.txt"
  for ((s = 1; s <= SEEDS; s++)); do
    rc=0
    rm -f "$TMP/p.json"
    "$CFREE" plan "$cfg" --seed "$s" --time-limit "$TIME" --no-simplify \
      ${VALIDATION:+--validation "$VALIDATION"} --json "$TMP/p.json" > /dev/null 2> "$TMP/err.txt" || rc=$?
    # Exit 1: no solution within the limit (the JSON says so); 2: bad input.
    if [ "$rc" -le 1 ] && [ -f "$TMP/p.json" ]; then
      python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(int(d['solved']), 1000*d['time_s'])" "$TMP/p.json" >> "$TMP/cfree.txt"
    else
      echo "cfree failed on $cfg: $(cat "$TMP/err.txt")" >&2
      echo "0 inf" >> "$TMP/cfree.txt"
    fi
  done
  python3 - "$cfg" "$TMP/ompl.txt" "$TMP/cfree.txt" <<'PY'
import math, statistics, sys
cfg, o, c = sys.argv[1:4]
om = [(int(l.split()[3]), float(l.split()[5])) for l in open(o)]
cf = [(int(l.split()[0]), float(l.split()[1])) for l in open(c)]
def med(runs):
    t = sorted(ms if ok else math.inf for ok, ms in runs)
    return statistics.median(t) if t else math.inf
mo, mc = med(om), med(cf)
ratio = mo / mc if math.isfinite(mc) and math.isfinite(mo) else float("nan")
fmt = lambda x: "unsolved" if not math.isfinite(x) else f"{x:.1f} ms"
print(f"{cfg}: OMPL+FCL {sum(k for k, _ in om)}/{len(om)} median {fmt(mo)}; "
      f"cfree {sum(k for k, _ in cf)}/{len(cf)} median {fmt(mc)}; ratio {ratio:.1f}x")
PY
done
