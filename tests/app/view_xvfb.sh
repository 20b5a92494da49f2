#!/usr/bin/env bash
# view_xvfb.sh CASE CLI CHECKER SCRATCH: `crowdsynth view` in a virtual X server (Xvfb, 24-bit
# screen, started by this script), with the environment of the CLI tests (lavapipe, validation
# incl. synchronization; view exits 1 on any validation message). Exit 77 (skipped) without Xvfb.
#   compare: frame 0 of the default scene, 640x360, must match `render` of the same frame (same
#            camera: the scene's first camera key) below the text band, which must hold text.
#   script:  a scripted run (group selection, a click at the window centre, a style key, pause,
#            single step); the state file must show the group sent to the orbit target (0, 5),
#            its style blending in, the pause and the step.
#   resize:  a scripted orbit drag, wheel zoom and window resize (swapchain and offscreen target
#            recreated); the screenshot must have the new size, the camera the dragged angle and
#            zoomed distance.
#   no_device: a display but no Vulkan driver: one error line, exit 1, nothing written.
set -u
case=$1; cli=$2; checker=$3; out=$4/view_$1
command -v Xvfb >/dev/null || { echo "Xvfb not installed: skipped"; exit 77; }
rm -rf "$out" && mkdir -p "$out"
# Xvfb is started here, not through xvfb-run: xvfb-run's own clean-up (removing its auth folder)
# can fail after the command ran and then replaces the command's exit status with 5. -displayfd
# picks a free display and writes its number once the server accepts connections; with no -auth
# the server admits local clients only.
xvfb_pid=
stop_xvfb() { [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null && wait "$xvfb_pid" 2>/dev/null; xvfb_pid=; }
trap stop_xvfb EXIT
xvfb() {
  rm -f "$out/display"
  Xvfb -displayfd 3 -screen 0 1280x720x24 -nolisten tcp 3>"$out/display" >"$out/xvfb.log" 2>&1 &
  xvfb_pid=$!
  local i
  for i in $(seq 200); do
    grep -q '^[0-9][0-9]*$' "$out/display" 2>/dev/null && break
    kill -0 "$xvfb_pid" 2>/dev/null || { cat "$out/xvfb.log"; fail "Xvfb did not start"; }
    sleep 0.05
  done
  grep -q '^[0-9][0-9]*$' "$out/display" || { cat "$out/xvfb.log"; fail "Xvfb gave no display in 10 s"; }
  DISPLAY=":$(cat "$out/display")" XAUTHORITY=/dev/null "$@"
  local rc=$?
  stop_xvfb
  return $rc
}
fail() { echo "FAIL: $*"; exit 1; }

case $case in
  compare)
    xvfb "$cli" view --width 640 --height 360 --samples 1 --frames 1 --screenshot "$out/view.png" \
      >"$out/view.log" 2>&1 || { cat "$out/view.log"; fail "view exited $?"; }
    cat "$out/view.log"
    "$cli" render --frames 1 --width 640 --height 360 --samples 1 --out "$out/render" >"$out/render.log" 2>&1 \
      || { cat "$out/render.log"; fail "render failed"; }
    # Text band: two lines of 14 font pixels x scale 2 (render/overlay_text.h, app/viewer/view_present.h).
    "$checker" "$out/view.png" "$out/render/frame_00000.png" 56 || exit 1
    ;;
  script)
    cat >"$out/input.txt" <<'SCRIPT'
# group 2 (east-bound), sent to the point under the window centre, style 5 (angry), then pause and step
at frame 1 key tab
at frame 2 click 320 180
at frame 3 key 5
at frame 5 key space
at frame 6 key .
SCRIPT
    xvfb "$cli" view --width 640 --height 360 --samples 1 --frames 8 --frame-dt 0.05 --script "$out/input.txt" \
      --screenshot "$out/view.png" --state-out "$out/state.json" >"$out/view.log" 2>&1 \
      || { cat "$out/view.log"; fail "view exited with an error"; }
    cat "$out/view.log" "$out/state.json"
    test -s "$out/view.png" || fail "no screenshot"
    grep -q '"frames": 8,' "$out/state.json" || fail "not 8 frames"
    grep -q '"selected_group": 1,' "$out/state.json" || fail "Tab did not select group 2"
    grep -q '"paused": true,' "$out/state.json" || fail "space did not pause"
    # 5 frames of 0.05 s run (0.25 s, 15 or 16 steps of 1/60 s), then one single step.
    awk '/"time":/ { gsub(/[",]/, ""); t = $2; exit !(t > 0.26 && t < 0.29) }' "$out/state.json" \
      || fail "time is not 0.25 s plus one step"
    group=$(grep '"name": "east-bound"' "$out/state.json") || fail "no east-bound group"
    echo "$group" | awk '{
        match($0, /"goal": \[[^]]*\]/); split(substr($0, RSTART + 9, RLENGTH - 10), g, ", ");
        exit !(g[1] > -0.1 && g[1] < 0.1 && g[2] > 4.9 && g[2] < 5.1) }' \
      || fail "the click did not send east-bound to the orbit target (0, 5)"
    # Style 5 (the model's 5th, angry) blends in over 1 s from frame 3 (t = 0.15): partly there.
    echo "$group" | awk '{
        match($0, /"blend": \{[^}]*\}/); n = split(substr($0, RSTART + 10, RLENGTH - 11), kv, ", ");
        split(kv[5], w, ": "); exit !(n >= 5 && w[2] > 0.05 && w[2] < 0.5) }' \
      || fail "style 5 is not blending in"
    test "$(grep -c '"goal": null' "$out/state.json")" -eq 5 || fail "other groups got a goal"
    ;;
  resize)
    cat >"$out/input.txt" <<'SCRIPT'
at frame 1 drag left 200 200 300 200
at frame 1 scroll 2
at frame 2 resize 480 270
SCRIPT
    xvfb "$cli" view --width 640 --height 360 --samples 4 --frames 6 --frame-dt 0.05 --script "$out/input.txt" \
      --screenshot "$out/view.png" --state-out "$out/state.json" >"$out/view.log" 2>&1 \
      || { cat "$out/view.log"; fail "view exited with an error"; }
    cat "$out/view.log" "$out/state.json"
    # PNG IHDR: width and height, big-endian, at bytes 16..23.
    size=$(od -An -tu1 -j16 -N8 "$out/view.png" | awk '{ print $3 * 256 + $4 "x" $7 * 256 + $8 }')
    test "$size" = "480x270" || fail "screenshot is $size, not 480x270"
    # The default scene's first camera key: distance 32.26 m, azimuth -3.95 degrees. The drag:
    # 100 pixels x 0.3 degrees; the wheel: 2 notches x 0.85.
    awk '/"camera":/ { gsub(/[,}\]]/, " "); for (i = 1; i <= NF; ++i) { if ($i == "\"distance\":") d = $(i + 1);
         if ($i == "\"azimuth\":") a = $(i + 1) } exit !(d > 23.2 && d < 23.4 && a > 25.9 && a < 26.2) }' \
      "$out/state.json" || fail "the drag and the wheel did not orbit and zoom the camera"
    ;;
  no_device)
    # No Vulkan driver at all: one line, exit 1, no screenshot.
    VK_DRIVER_FILES=/nonexistent/icd.json xvfb "$cli" view --frames 1 --screenshot "$out/view.png" >"$out/view.log" 2>&1
    rc=$?
    cat "$out/view.log"
    test $rc -eq 1 || fail "exit code $rc, not 1"
    grep -Eq "^crowdsynth: error: .*(no Vulkan driver|no Vulkan device)" "$out/view.log" || fail "no clear error line"
    test "$(wc -l <"$out/view.log")" -eq 1 || fail "more than one line of output"
    test ! -e "$out/view.png" || fail "a screenshot was written"
    ;;
  *) fail "unknown case $case" ;;
esac
echo "ok"
