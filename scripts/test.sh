#!/usr/bin/env bash
# Every test cfree has, from a fresh checkout: formatting, lints, unit/property/CLI tests,
# the Python package (built with `pip install .` into target/py-venv, tested with pytest),
# and a compile of the criterion benchmarks (they are run by hand, see bench/).
# Needs: cargo, python3 (with venv); everything else comes from crates.io and PyPI (and, for
# the viewer's browser test, Debian's chromium and chromium-driver where apt-get can install them).
set -euo pipefail
cd "$(dirname "$0")/.."

# The toolchain's own components; a no-op where they are installed already.
if command -v rustup >/dev/null 2>&1; then
  rustup component add rustfmt clippy >/dev/null 2>&1 || true
fi

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy --all-targets -D warnings"
cargo clippy --workspace --all-targets --release -- -D warnings
echo "== cargo doc (the library's docs build without warnings: broken links, missing docs)"
RUSTDOCFLAGS="-D warnings" cargo doc --release --no-deps -p cfree
echo "== the lean library build (no physics engine) compiles and lints clean"
cargo clippy --release -p cfree --no-default-features --lib --tests -- -D warnings
echo "== cargo test (the fuzz targets run CFREE_FUZZ_SECS each: 2 s by default)"
CFREE_FUZZ_SECS=${CFREE_FUZZ_SECS:-2} cargo test --workspace --release
echo "== Python package: pip install . (maturin), then pytest"
PY=${PYTHON:-python3}
VENV=target/py-venv
[ -x "$VENV/bin/python" ] || "$PY" -m venv "$VENV"
"$VENV/bin/pip" install -q --disable-pip-version-check -r python/requirements-test.txt
# The viewer's browser test needs Chromium and its driver: installed with apt-get where they
# are missing and this runs as root with apt (best effort: without them the test skips).
if ! command -v chromedriver >/dev/null 2>&1 && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
  echo "== apt-get install chromium chromium-driver (for python/tests/test_viewer.py)"
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver) >/dev/null 2>&1 \
    || echo "   (apt-get failed: the browser test will skip)"
fi
"$VENV/bin/pip" install -q --disable-pip-version-check .
(cd python/tests && "../../$VENV/bin/python" -m pytest -q)
echo "== criterion benchmarks compile"
cargo bench --workspace --no-run
echo "== all tests passed"
