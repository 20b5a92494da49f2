#!/usr/bin/env bash
# The render farm end to end: record a scene (simulate --out), render it in one run from the
# recording, as 4 ranges in parallel (GNU parallel running tools/farm/render-share, i.e. the
# frame-range mapping the Slurm and Kubernetes jobs use) into one shared folder, and with a plain
# `render --scene`; every frame must be byte-identical across the three (and across a range of
# the plain scene and a share redone with --resume).
# Usage: farm_ranges.sh CROWDSYNTH SCENE SCRATCH FRAMES
set -euo pipefail
cli=$1 scene=$2 d=$3 frames=$4
farm=$(cd "$(dirname "$0")/../../tools/farm" && pwd)
command -v parallel >/dev/null || { echo "GNU parallel is not installed (tools/setup installs it)"; exit 1; }
rm -rf "$d"; mkdir -p "$d"
size=(--width 160 --height 96 --samples 4)
"$cli" simulate --scene "$scene" --out "$d/state.bin" --frames "$frames" --fps 30
test -f "$d/state.bin" && ! test -e "$d/state.bin.tmp"
"$cli" render --state "$d/state.bin" "${size[@]}" --out "$d/one"
"$cli" render --scene "$scene" --frames "$frames" "${size[@]}" --out "$d/plain"
export CROWDSYNTH=$cli
parallel --halt now,fail=1 -j 2 "$farm/render-share" {} 4 "$frames" "$d/state.bin" "$d/ranges" "${size[@]}" ::: 0 1 2 3
n=0
for ((f = 0; f < frames; f++)); do
  name=$(printf 'frame_%05d.png' "$f")
  cmp "$d/one/$name" "$d/ranges/$name"
  cmp "$d/one/$name" "$d/plain/$name"
  n=$((n + 1))
done
# Exactly the frames, one manifest per range, nothing else.
test "$(ls "$d/ranges" | grep -c '^frame_')" -eq "$frames"
test "$(ls "$d/ranges" | grep -c '^render_[0-9]*_[0-9]*\.json$')" -eq 4
test -z "$(ls "$d/ranges" | grep -v -e '^frame_[0-9]*\.png$' -e '^render_[0-9]*_[0-9]*\.json$')"
# A range of a plain scene (no recording: the frames before it are simulated undrawn) is the same.
"$cli" render --scene "$scene" --frames 3:$frames "${size[@]}" --out "$d/scene_range"
for ((f = 3; f < frames; f++)); do name=$(printf 'frame_%05d.png' "$f"); cmp "$d/one/$name" "$d/scene_range/$name"; done
! test -e "$d/scene_range/frame_00002.png"
# A lost frame of one share is redone alone with --resume (the share's own manifest), identical.
r1=$("$farm/frame-range" 1 4 "$frames")
lost=$(printf 'frame_%05d.png' $(( ${r1#*:} - 1 )))
rm "$d/ranges/$lost"
"$farm/render-share" 1 4 "$frames" "$d/state.bin" "$d/ranges" "${size[@]}" --resume | grep -q "wrote 1 frames"
cmp "$d/one/$lost" "$d/ranges/$lost"
"$farm/render-share" 1 4 "$frames" "$d/state.bin" "$d/ranges" "${size[@]}" --resume | grep -q "nothing to resume"
# Frames differ over time (the comparison is not of identical still images).
! cmp -s "$d/one/frame_00000.png" "$d/one/$(printf 'frame_%05d.png' $((frames - 1)))"
echo "ok: $n frames identical in one run, 4 parallel ranges and a plain render --scene"
