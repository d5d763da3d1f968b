#!/usr/bin/env bash
# Rebuilds three.bundle.min.js: the parts of three.js (npm `three`, MIT) that viewer.js uses,
# OrbitControls included, as one minified IIFE setting the global `CFREE_THREE`, so that the
# page needs no module loading and works offline from file:// and inside a Jupyter iframe.
# Needs node and npm (registry access); run from anywhere. Add a name to three-entry.js when
# viewer.js needs another class.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
version=${THREE_VERSION:-0.182.0}
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
npm init -y >/dev/null
npm install --no-audit --no-fund "three@$version" esbuild@0.25 >/dev/null
cp "$here/three-entry.js" .
npx esbuild three-entry.js --bundle --minify --format=iife --global-name=CFREE_THREE \
  --legal-comments=none --outfile=bundle.js
{
  release=${version#0.}
  printf '/**\n * three.js r%s (npm three@%s), the parts the cfree viewer uses, with OrbitControls:\n' "${release%%.*}" "$version"
  printf ' * bundled by build-three.sh (esbuild, IIFE, global CFREE_THREE).\n * @license\n'
  printf ' * Copyright 2010-2025 Three.js Authors\n * SPDX-License-Identifier: MIT (see LICENSE-three.txt)\n */\n'
  cat bundle.js
} >"$here/three.bundle.min.js"
cp node_modules/three/LICENSE "$here/LICENSE-three.txt"
echo "wrote $here/three.bundle.min.js ($(wc -c <"$here/three.bundle.min.js") bytes)"
