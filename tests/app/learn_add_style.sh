#!/usr/bin/env bash
# learn_add_style.sh CROWDSYNTH SOURCE_DIR SCRATCH [MOCAP]: `crowdsynth learn --add-style`.
# Without MOCAP: every bad input exits 2 with its one-line message and writes nothing. With MOCAP
# (skipped, exit 77, when the folder is absent): a CMU-16 walk the default model was not learned
# from is added as style "mine", the model lists it, and `render --styles mine` renders it.
set -u
cli=$1; src=$2; scratch=$3; mocap=${4:-}
rm -rf "$scratch"; mkdir -p "$scratch"
bad=$src/tests/bad_inputs/learn
# The joint maps are found next to the config (<config folder>/joint_maps).
learn=(learn --config "$src/learning/configs/default.json")
failed=0
# expect CODE REGEX ARGS...: the run exits with CODE, its output matches REGEX, and (for code 2
# while $clean is 1) nothing is left in the scratch folder.
clean=1
expect() {
  local code=$1 regex=$2; shift 2
  local out rc
  out=$("$cli" "$@" 2>&1 </dev/null); rc=$?
  local why=""
  [ "$rc" = "$code" ] || why="exit code $rc, wanted $code"
  [ -z "$why" ] && ! printf '%s' "$out" | grep -Eq -- "$regex" && why="output does not match /$regex/"
  [ -z "$why" ] && [ "$code" = 2 ] && [ "$clean" = 1 ] && [ -n "$(ls -A "$scratch")" ] && why="left files behind: $(ls -A "$scratch")"
  if [ -n "$why" ]; then failed=$((failed + 1)); echo "FAIL $*: $why"; echo "$out" | sed 's/^/    /'; fi
}
out=$scratch/m2.csm
if [ -z "$mocap" ]; then
  walk=$bad/walk_in_place.bvh
  expect 2 "--add-style: 'mine' is not NAME=FILE\.bvh" "${learn[@]}" --add-style mine --out "$out"
  expect 2 "--add-style: '=x\.bvh' is not NAME=FILE\.bvh" "${learn[@]}" --add-style =x.bvh --out "$out"
  expect 2 "--add-style needs --out" "${learn[@]}" --add-style "mine=$walk"
  expect 2 "already has a style 'angry'" "${learn[@]}" --add-style "angry=$walk" --out "$out"
  expect 2 "style name 'a b' may only contain" "${learn[@]}" --add-style "a b=$walk" --out "$out"
  expect 2 "no_such\.bvh" "${learn[@]}" --add-style "mine=$bad/no_such.bvh" --out "$out"
  expect 2 "not_a_bvh\.bvh:[0-9]+:" "${learn[@]}" --add-style "mine=$bad/not_a_bvh.bvh" --out "$out"
  expect 2 "legs_only\.bvh: unknown skeleton: .*--joint-map" "${learn[@]}" --add-style "mine=$bad/legs_only.bvh" --out "$out"
  expect 2 "--add-style mine: no usable gait cycle in .*standing\.bvh" "${learn[@]}" --add-style "mine=$bad/standing.bvh" --out "$out"
  expect 2 "--add-style mine: no usable gait cycle in .*walk_in_place\.bvh.*mean forward speed" "${learn[@]}" --add-style "mine=$walk" --out "$out"
  expect 2 "--joint-map: joint map .*no_such_map\.json does not exist" "${learn[@]}" --add-style "mine=$walk" --joint-map no_such_map --out "$out"
  expect 2 "--add-style: the joint-map folder .*tests/data/joint_maps does not exist" learn --config "$src/tests/data/learn_smoke.json" --add-style "mine=$walk" --out "$out"
  expect 2 "joint_maps/missing_joint\.json: joints\.rhand: missing" learn --config "$bad/walk_in_place_clip.json" --add-style "mine=$walk" --out "$out"
  expect 2 "--model belongs to --add-style" "${learn[@]}" --model "$src/assets/default_model.csm" --out "$out"
  expect 2 "--report, --sources, --seed and --mocap belong to the full learning run" "${learn[@]}" --add-style "mine=$walk" --sources 2 --out "$out"
  if [ "$failed" -gt 0 ]; then echo "$failed bad inputs not refused as expected"; exit 1; fi
  echo "ok: every bad --add-style input exits 2 with its message and writes nothing"
  exit 0
fi
if [ ! -d "$mocap" ]; then echo "skipped: the mocap folder $mocap is absent"; exit 77; fi
clip="$mocap/lasagnaphil-gengine_cmu16-retargeted-30fps/16_31_walk.bvh"
expect 0 "wrote .*m2\.csm \([0-9]+ bytes, 8 styles, added 'mine': [0-9]+ cycles, VAF 0\.[0-9]+\)" \
  "${learn[@]}" --add-style "mine=$clip" --out "$out"
expect 0 "joint map cmu16_retargeted \(detected from the joint names\)" "${learn[@]}" --add-style "mine=$clip" --out "$out"
expect 0 "wrote 1 frames" render --model "$out" --styles mine --count 4 --frames 1 --width 320 --height 180 \
  --out "$scratch/render"
[ -s "$scratch/render/frame_00000.png" ] || { failed=$((failed + 1)); echo "FAIL: no frame_00000.png"; }
clean=0
# Adding to the model just written: the name is now taken there, and nothing is overwritten.
before=$(cksum < "$out")
expect 2 "m2\.csm already has a style 'mine'" "${learn[@]}" --add-style "mine=$clip" --model "$out" --out "$out"
[ "$(cksum < "$out")" = "$before" ] || { failed=$((failed + 1)); echo "FAIL: the refused run changed $out"; }
if [ "$failed" -gt 0 ]; then echo "$failed checks failed"; exit 1; fi
echo "ok: 16_31_walk added as 'mine' and rendered"
