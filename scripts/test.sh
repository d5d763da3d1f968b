#!/usr/bin/env bash
# Every test cfree has, from a fresh checkout: formatting, lints, unit/property/CLI tests,
# and a compile of the criterion benchmarks (they are run by hand, see bench/).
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
echo "== cargo test"
cargo test --workspace --release
echo "== criterion benchmarks compile"
cargo bench --workspace --no-run
echo "== all tests passed"
