#!/usr/bin/env bash
# render_video.sh CASE CLI SCRATCH SCENE [COMPARE]: `crowdsynth render --video` end to end (run
# with VK_DRIVER_FILES pinned to lavapipe by CTest).
#   stream:     12 frames at 24 fps, 320x180 -> ffprobe: h264, yuv420p, 320x180, 24/1, 12 frames,
#               BT.709 colour space, transfer and primaries, limited (tv) range;
#               no PNG, no temporary file next to it. Exit 77 (skip) without ffmpeg/ffprobe.
#   frames:     the same 12 frames (8 fps, so that neighbouring frames differ clearly; 160x96)
#               rendered as PNGs and with --video; ffmpeg decodes the video to 12 frames, and
#               decoded frame k is closest to PNG frame k for every k, within a mean abs
#               difference of 3/255 (measured 1.8-2.0; to the neighbouring frames 3.0-4.0; the
#               check is COMPARE, compare_video_frames). Both runs print their final progress
#               line ("12/12 frames") on stderr and "wrote 12 frames" on stdout. Exit 77 (skip)
#               without ffmpeg.
#   no_ffmpeg:  PATH without ffmpeg -> exit 1 naming ffmpeg, nothing written.
#   ffmpeg_fails: an ffmpeg that fails after reading its input -> exit 1 with its message, no
#               video and no temporary file.
set -u
case_name=$1; cli=$2; scratch=$3; scene=$4
dir=$scratch/video_$case_name
rm -rf "$dir"; mkdir -p "$dir"
fail() { echo "FAIL: $*"; exit 1; }
render() { "$cli" render --scene "$scene" --width 320 --height 180 --samples 1 "$@"; }

case $case_name in
stream)
  if ! command -v ffmpeg >/dev/null || ! command -v ffprobe >/dev/null; then
    echo "SKIP: ffmpeg/ffprobe not installed (tools/setup installs them)"; exit 77
  fi
  out=$(render --frames 12 --fps 24 --video "$dir/crowd.mp4" 2>&1) || fail "render failed: $out"
  echo "$out"
  echo "$out" | grep -q "wrote 12 frames" || fail "no 'wrote 12 frames' line"
  probe=$(ffprobe -v error -select_streams v:0 -count_frames -of default=noprint_wrappers=1 \
    -show_entries stream=codec_name,pix_fmt,width,height,r_frame_rate,nb_read_frames,color_space,color_transfer,color_primaries,color_range \
    "$dir/crowd.mp4") \
    || fail "ffprobe cannot read the video"
  echo "$probe"
  for want in codec_name=h264 pix_fmt=yuv420p width=320 height=180 r_frame_rate=24/1 nb_read_frames=12 \
              color_space=bt709 color_transfer=bt709 color_primaries=bt709 color_range=tv; do
    echo "$probe" | grep -qx "$want" || fail "ffprobe does not report $want"
  done
  [ "$(ls "$dir")" = "crowd.mp4" ] || fail "unexpected files: $(ls "$dir")"
  ;;
webm)
  # The same stream as VP9 in WebM, for the web (where ffmpeg has libvpx-vp9).
  if ! command -v ffmpeg >/dev/null || ! command -v ffprobe >/dev/null; then
    echo "SKIP: ffmpeg/ffprobe not installed (tools/setup installs them)"; exit 77
  fi
  ffmpeg -hide_banner -encoders 2>/dev/null | grep -q libvpx-vp9 || { echo "SKIP: this ffmpeg has no libvpx-vp9"; exit 77; }
  out=$(render --frames 12 --fps 24 --video "$dir/crowd.webm" 2>&1) || fail "render failed: $out"
  probe=$(ffprobe -v error -select_streams v:0 -count_frames -of default=noprint_wrappers=1 \
    -show_entries stream=codec_name,pix_fmt,width,height,nb_read_frames,color_space,color_transfer,color_primaries,color_range \
    "$dir/crowd.webm") || fail "ffprobe cannot read the video"
  echo "$probe"
  for want in codec_name=vp9 pix_fmt=yuv420p width=320 height=180 nb_read_frames=12 \
              color_space=bt709 color_transfer=bt709 color_primaries=bt709 color_range=tv; do
    echo "$probe" | grep -qx "$want" || fail "ffprobe does not report $want"
  done
  [ "$(ls "$dir")" = "crowd.webm" ] || fail "unexpected files: $(ls "$dir")"
  ;;
frames)
  command -v ffmpeg >/dev/null || { echo "SKIP: ffmpeg not installed (tools/setup installs it)"; exit 77; }
  compare=$5
  small() { "$cli" render --scene "$scene" --width 160 --height 96 --samples 1 --frames 12 --fps 8 "$@"; }
  small --out "$dir/png" >"$dir/png.out" 2>"$dir/png.err" || { cat "$dir/png.out" "$dir/png.err"; fail "PNG render failed"; }
  small --video "$dir/crowd.mp4" >"$dir/video.out" 2>"$dir/video.err" \
    || { cat "$dir/video.out" "$dir/video.err"; fail "video render failed"; }
  cat "$dir/png.out" "$dir/png.err" "$dir/video.out" "$dir/video.err"
  grep -q "^wrote 12 frames to " "$dir/png.out" || fail "PNG run: no 'wrote 12 frames' on stdout"
  grep -q "^wrote 12 frames to " "$dir/video.out" || fail "video run: no 'wrote 12 frames' on stdout"
  # Progress (app/progress.h) on stderr: plain lines when it is not a terminal, the last 12/12.
  grep -q "^render: 12/12 frames (" "$dir/png.err" || fail "PNG run: no final progress line on stderr"
  grep -q "^render (video): 12/12 frames (" "$dir/video.err" || fail "video run: no final progress line on stderr"
  mkdir -p "$dir/decoded"
  ffmpeg -v error -i "$dir/crowd.mp4" -start_number 0 "$dir/decoded/frame_%05d.png" || fail "ffmpeg cannot decode"
  n=$(ls "$dir/decoded" | wc -l)
  [ "$n" -eq 12 ] || fail "the video decodes to $n frames, not 12"
  "$compare" "$dir/png" "$dir/decoded" 12 3 || fail "decoded frames do not match the PNG frames"
  ;;
no_ffmpeg)
  out=$(PATH=/nonexistent "$cli" render --scene "$scene" --width 320 --height 180 --frames 2 \
        --video "$dir/crowd.mp4" 2>&1); rc=$?
  echo "$out"
  [ $rc -eq 1 ] || fail "exit code $rc, expected 1"
  echo "$out" | grep -q "needs ffmpeg, which is not on PATH" || fail "no clear message"
  [ -z "$(ls "$dir")" ] || fail "files written: $(ls "$dir")"
  ;;
ffmpeg_fails)
  mkdir -p "$dir/bin"
  printf '#!/bin/sh\ncat > /dev/null\necho "fake ffmpeg: encoder exploded" >&2\nexit 5\n' > "$dir/bin/ffmpeg"
  chmod +x "$dir/bin/ffmpeg"
  out=$(PATH="$dir/bin:$PATH" render --frames 3 --video "$dir/crowd.mp4" 2>&1); rc=$?
  echo "$out"
  [ $rc -eq 1 ] || fail "exit code $rc, expected 1"
  echo "$out" | grep -q "ffmpeg failed (exit code 5)" || fail "no exit status in the message"
  echo "$out" | grep -q "encoder exploded" || fail "ffmpeg's message is not shown"
  [ "$(ls "$dir")" = "bin" ] || fail "files written: $(ls "$dir")"
  ;;
*) fail "unknown case $case_name" ;;
esac
echo "ok: $case_name"
