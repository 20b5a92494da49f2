#!/usr/bin/env bash
# Recorded bodies on the farm path: a scene whose groups wear glTF characters and/or sizes
# (height_scale, height_jitter, width_jitter) is recorded (simulate --out, state format version 7),
# rendered in one run from the recording, as 4 ranges in parallel (tools/farm/render-share) and
# with a plain `render --scene`; every frame must be byte-identical across the three.
# Usage: farm_bodies.sh CROWDSYNTH SCENE SCRATCH FRAMES [NEEDED_FILE]
# Exits 77 (skipped) when NEEDED_FILE (e.g. the shared Knight the scene's character loads) is absent.
set -euo pipefail
cli=$1 scene=$2 d=$3 frames=$4 needed=${5:-}
if [ -n "$needed" ] && ! [ -f "$needed" ]; then echo "skip: $needed is absent"; exit 77; fi
farm=$(cd "$(dirname "$0")/../../tools/farm" && pwd)
command -v parallel >/dev/null || { echo "GNU parallel is not installed (tools/setup installs it)"; exit 1; }
rm -rf "$d"; mkdir -p "$d"
size=(--width 160 --height 96 --samples 4)
"$cli" simulate --scene "$scene" --out "$d/state.bin" --frames "$frames" --fps 30
# Version 7 (u32 at offset 8): the file carries the bodies, checksums, stride amplitudes, foot plants
# and swing clearances (both on a foot being let go).
test "$(od -An -tu4 -j8 -N4 "$d/state.bin" | tr -d ' ')" = 7
"$cli" render --state "$d/state.bin" "${size[@]}" --out "$d/one"
"$cli" render --scene "$scene" --frames "$frames" "${size[@]}" --out "$d/plain"
export CROWDSYNTH=$cli
parallel --halt now,fail=1 -j 2 "$farm/render-share" {} 4 "$frames" "$d/state.bin" "$d/ranges" "${size[@]}" ::: 0 1 2 3
for ((f = 0; f < frames; f++)); do
  name=$(printf 'frame_%05d.png' "$f")
  cmp "$d/one/$name" "$d/ranges/$name"
  cmp "$d/one/$name" "$d/plain/$name"
done
test "$(ls "$d/ranges" | grep -c '^frame_')" -eq "$frames"
! cmp -s "$d/one/frame_00000.png" "$d/one/$(printf 'frame_%05d.png' $((frames - 1)))"
echo "ok: $frames frames identical in one run, 4 parallel ranges and a plain render --scene"
