#!/usr/bin/env bash
# A state file names the character files its bodies were loaded from (absolute paths) with each
# body's fingerprint. With a small valid character (tests/bad_inputs/character/tiny_legs.gltf, no
# ../shared needed): a recording renders the same bytes as render --scene; an edit that does not
# change the body (whitespace) still renders; a changed character (its scale) and a missing one
# exit 2 with one line naming the state file, the body type and the character file, and write
# nothing.
# Usage: farm_character_changed.sh CROWDSYNTH SCRATCH TINY_LEGS_GLTF
set -euo pipefail
cli=$1 d=$2 gltf=$3
rm -rf "$d"; mkdir -p "$d"
write_character() {  # $1: extra JSON fields
  cat > "$d/tiny.json" <<JSON
{"name": "tiny-legs", "gltf": "$gltf", $1
 "joint_map": {"pelvis": "hips", "lfemur": "legL", "lfoot": "footL", "rfemur": "legR", "rfoot": "footR",
               "thorax": "chest"}}
JSON
}
write_character ""
cat > "$d/scene.json" <<'JSON'
{"name": "tiny", "duration": 1, "seed": 2, "groups": [
 {"name": "tiny", "count": 2, "character": "tiny.json", "style": "straight", "heading": 0, "height_scale": 3,
  "placement": {"pattern": "line", "from": [-1, 0], "to": [1, 0]}, "goals": [[0, 10]], "goals_relative": true},
 {"name": "walkers", "count": 2, "style": "straight", "heading": 0, "width_jitter": 0.2,
  "placement": {"pattern": "line", "from": [-1, -2], "to": [1, -2]}, "goals": [[0, 10]], "goals_relative": true}],
 "camera": {"keys": [{"t": 0, "position": [3, 2, 4], "target": [0, 0.6, -1]}]}}
JSON
size=(--width 96 --height 64 --samples 1)
"$cli" simulate --scene "$d/scene.json" --out "$d/state.bin" --frames 3 --fps 30
# The recorded path is the character file's absolute path.
grep -aq "$(cd "$d" && pwd -P)/tiny.json" "$d/state.bin"
"$cli" render --state "$d/state.bin" --frames 2:3 "${size[@]}" --out "$d/state"
"$cli" render --scene "$d/scene.json" --frames 2:3 "${size[@]}" --out "$d/scene"
cmp "$d/state/frame_00002.png" "$d/scene/frame_00002.png"
expect_fail() {  # $1: regex the one-line message must match; $2: output folder that must not appear
  set +e
  out=$("$cli" render --state "$d/state.bin" --frames 2:3 "${size[@]}" --out "$2" 2>&1); rc=$?
  set -e
  [ "$rc" = 2 ] || { echo "expected exit 2, got $rc: $out"; exit 1; }
  echo "$out" | grep -Eq -- "$1" || { echo "output does not match /$1/: $out"; exit 1; }
  [ "$(echo "$out" | grep -c .)" = 1 ] || { echo "not one line: $out"; exit 1; }
  ! test -e "$2"
}
write_character '"scale": 1.0,'   # the same body: renders
"$cli" render --state "$d/state.bin" --frames 2:3 "${size[@]}" --out "$d/same"
cmp "$d/state/frame_00002.png" "$d/same/frame_00002.png"
write_character '"scale": 0.9,'   # another body
expect_fail "state\.bin: character files: body type 1 \(.*/tiny\.json\): the character has changed since the recording" \
  "$d/changed"
rm "$d/tiny.json"
expect_fail "state\.bin: character files: body type 1 \(.*/tiny\.json\): the character file is missing" "$d/missing"
echo "ok: recorded character renders as the scene; changed and missing character files refused"
