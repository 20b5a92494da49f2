#!/usr/bin/env bash
# gltf_validate.sh FILE...: the Khronos glTF-Validator on exported files, when it is installed:
# node plus the npm package gltf-validator, found through NODE_PATH (e.g.
#   npm install --prefix ~/gltf gltf-validator && export NODE_PATH=~/gltf/node_modules).
# Exits 77 (skipped) when either is missing; 1 on any validator error or warning.
set -u
here=$(cd "$(dirname "$0")" && pwd)
if ! command -v node >/dev/null || ! node -e "require.resolve('gltf-validator')" 2>/dev/null; then
  echo "skipped: node or the npm package gltf-validator (on NODE_PATH) is not installed"
  exit 77
fi
exec node "$here/gltf_validate.js" "$@"
