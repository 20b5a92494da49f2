#!/usr/bin/env bash
# render_interrupt.sh CASE CLI SCRATCH SCENE: interrupting `crowdsynth render` and --resume.
#   reference: an uninterrupted run of the sequence (the other cases compare with it).
#   sigint / sigterm: the signal arrives mid-run -> exit 130 / 143, only complete PNGs (each
#               ends with the IEND chunk, no .tmp files), fewer than all frames; then --resume
#               finishes the sequence and every frame equals the reference byte for byte.
#   sigkill:    killed hard (temporary files may stay) -> --resume removes them, fills the gaps
#               and matches the reference.
#   device-lost: the GPU reports VK_ERROR_DEVICE_LOST at the 40th frame submission (fault
#               injection, src/vk/commands.cpp) -> exit 1 with a message saying so, only complete
#               PNGs; --resume finishes the sequence and matches the reference.
#   full-disk:  the output folder is a 160 KiB tmpfs (mounted in a private mount namespace with
#               `unshare -rm`; skipped, exit 77, where that is not allowed) -> exit 1 naming the
#               frame and "No space left on device", no temporary files, every frame on the disk
#               equals the reference.
set -u
case_name=$1; cli=$2; scratch=$3; scene=$4
frames=300
ref=$scratch/interrupt_reference
dir=$scratch/interrupt_$case_name
fail() { echo "FAIL: $*"; exit 1; }
args=(render --scene "$scene" --frames $frames --width 96 --height 64 --samples 1 --png-threads 1)

complete_pngs_only() {
  local n=0
  for f in "$1"/*; do
    case $(basename "$f") in
      render.json) ;;
      frame_?????.png)
        [ "$(tail -c 12 "$f" | od -An -tx1 | tr -d ' \n')" = "0000000049454e44ae426082" ] \
          || fail "$f is not a complete PNG"
        n=$((n + 1)) ;;
      *) fail "unexpected file $f" ;;
    esac
  done
  echo "$n complete frames"
  [ "$n" -lt $frames ] || fail "the run was not interrupted (all $frames frames written)"
}

same_as_reference() {
  for i in $(seq -f %05g 0 $((frames - 1))); do
    cmp "$ref/frame_$i.png" "$1/frame_$i.png" || fail "frame $i differs from the uninterrupted run"
  done
  echo "all $frames frames equal the uninterrupted run"
}

# Starts a render in the background and sends $1 once frame 5 exists.
interrupt_with() {
  rm -rf "$dir"
  "$cli" "${args[@]}" --out "$dir" > "$dir.log" 2>&1 &
  local pid=$!
  for _ in $(seq 1 3000); do [ -f "$dir/frame_00005.png" ] && break; sleep 0.01; done
  kill -s "$1" $pid
  wait $pid; rc=$?
  cat "$dir.log"
}

resume() {
  out=$("$cli" "${args[@]}" --out "$dir" --resume 2>&1) || fail "resume failed: $out"
  echo "$out"
  echo "$out" | grep -q "resuming at frame" || fail "resume did not continue the sequence"
}

case $case_name in
reference)
  rm -rf "$ref"
  "$cli" "${args[@]}" --out "$ref" || fail "reference render failed"
  [ -f "$ref/frame_$(printf %05d $((frames - 1))).png" ] || fail "reference incomplete"
  ;;
sigint | sigterm)
  sig=${case_name#sig}; sig=${sig^^}
  interrupt_with "$sig"
  want=$([ "$sig" = INT ] && echo 130 || echo 143)
  [ "$rc" -eq "$want" ] || fail "exit code $rc, expected $want"
  grep -q "interrupted by SIG$sig" "$dir.log" || fail "no interruption message"
  complete_pngs_only "$dir"
  resume
  same_as_reference "$dir"
  ;;
sigkill)
  interrupt_with KILL
  [ "$rc" -eq 137 ] || fail "exit code $rc, expected 137"
  # Simulate the worst case of a hard kill: a half-written temporary and a gap in the sequence.
  last=$(ls "$dir" | grep -c '^frame_.*\.png$')
  head -c 100 "$ref/frame_00001.png" > "$dir/frame_$(printf %05d $last).png.tmp"
  rm -f "$dir/frame_00003.png"
  resume
  [ -z "$(ls "$dir" | grep '\.tmp$')" ] || fail "temporary files left"
  same_as_reference "$dir"
  ;;
device-lost)
  rm -rf "$dir"
  CROWDSYNTH_INJECT_DEVICE_LOST=40 "$cli" "${args[@]}" --out "$dir" > "$dir.log" 2>&1; rc=$?
  cat "$dir.log"
  [ "$rc" -eq 1 ] || fail "exit code $rc, expected 1"
  grep -q "the Vulkan device was lost at frame [0-9]* (.*VK_ERROR_DEVICE_LOST.*); frames 0-[0-9]* are complete in .*--resume" \
    "$dir.log" || fail "the message does not say the device was lost and which frames are complete"
  ! grep -qi "validation" "$dir.log" || fail "Vulkan validation messages while handling the loss"
  complete_pngs_only "$dir"
  resume
  same_as_reference "$dir"
  ;;
full-disk)
  if ! unshare -rm true 2>/dev/null; then
    echo "SKIP: cannot make a private mount namespace here (unshare -rm)"; exit 77
  fi
  rm -rf "$dir"; mkdir -p "$dir"
  # Inside the namespace: mount, render into the small disk, check what is on it before the
  # mount goes away with the namespace.
  unshare -rm bash -c '
    set -u; dir=$1; ref=$2; shift 2
    mount -t tmpfs -o size=160k tmpfs "$dir" || { echo "SKIP: tmpfs mount refused"; exit 77; }
    "$@" --out "$dir" > "$dir.log" 2>&1; rc=$?
    cat "$dir.log"
    [ "$rc" -eq 1 ] || { echo "FAIL: exit code $rc, expected 1"; exit 1; }
    grep -q "No space left on device" "$dir.log" || { echo "FAIL: no disk-full message"; exit 1; }
    grep -q "frame_[0-9]*\.png" "$dir.log" || { echo "FAIL: the message does not name the frame"; exit 1; }
    n=0
    for f in "$dir"/*; do
      case $(basename "$f") in
        render.json) ;;
        frame_?????.png) cmp "$f" "$ref/$(basename "$f")" || { echo "FAIL: $f differs"; exit 1; }; n=$((n + 1)) ;;
        *) echo "FAIL: unexpected file $f"; exit 1 ;;
      esac
    done
    [ "$n" -gt 0 ] || { echo "FAIL: no frame fitted (the disk is too small for the test)"; exit 1; }
    echo "$n complete frames on the full disk, each equal to the reference"
  ' full-disk "$dir" "$ref" "$cli" "${args[@]}"
  rc=$?
  [ "$rc" -eq 0 ] || exit "$rc"
  ;;
*) fail "unknown case $case_name" ;;
esac
echo "ok: $case_name"
