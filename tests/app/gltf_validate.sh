#!/usr/bin/env bash
# gltf_validate.sh FILE...: the Khronos glTF-Validator on exported files, when it is installed:
# node plus the npm package gltf-validator, in the project's .npm-tools/ (tools/setup) or found
# through NODE_PATH.
# Exits 77 (skipped) when either is missing; 1 on any validator error or warning.
set -u
here=$(cd "$(dirname "$0")" && pwd)
# tools/setup installs the validator into the project's .npm-tools/.
local_modules="$here/../../.npm-tools/node_modules"
[ -d "$local_modules" ] && export NODE_PATH="$local_modules${NODE_PATH:+:$NODE_PATH}"
if ! command -v node >/dev/null || ! node -e "require.resolve('gltf-validator')" 2>/dev/null; then
  echo "skipped: node or the npm package gltf-validator (on NODE_PATH) is not installed"
  exit 77
fi
exec node "$here/gltf_validate.js" "$@"
