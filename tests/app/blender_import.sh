#!/usr/bin/env bash
# blender_import.sh CROWDSYNTH SCENE CHARACTERS SCRATCH: exports the scene's CHARACTERS (a comma
# list) as one glTF and a synthesized walk as BVH, and imports both with Blender's own importers
# (blender_import.py, run by `blender -b`): one armature of 24 bones and its own action per
# character, the BVH's armature and action, and bone positions equal to the files' joints.
# Exits 77 (skipped) when blender is not on PATH (tools/setup does not install it: Debian's
# package is large); 1 on any failed check.
set -euo pipefail
[ $# -eq 4 ] || { echo "usage: blender_import.sh CROWDSYNTH SCENE CHARACTERS SCRATCH" >&2; exit 2; }
cli=$1 scene=$2 characters=$3 d=$4
if ! command -v blender >/dev/null; then
  echo "skipped: blender is not on PATH"
  exit 77
fi
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$d"
mkdir -p "$d"
"$cli" export-gltf --scene "$scene" --characters "$characters" --seconds 2 --out "$d/crowd.glb"
"$cli" export-bvh --style angry --seconds 1.5 --fps 24 --out "$d/walk.bvh"
# Blender's own settings and add-ons stay out (--factory-startup); a failed check exits 1.
blender -b --factory-startup --python-exit-code 1 --python "$here/blender_import.py" -- \
  "$d/crowd.glb" "$characters" 24 "$d/walk.bvh" >"$d/blender.log" 2>&1 || {
  cat "$d/blender.log"
  exit 1
}
grep -E '^(ok|FAILED):' "$d/blender.log"
