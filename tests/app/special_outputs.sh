#!/usr/bin/env bash
# special_outputs.sh CLI SCRATCH: outputs never replace a symbolic link, a FIFO or a device, and
# "-" is not taken as a file name. Each case must exit 2 with one line naming the flag, the path
# and what it is, leave the link, its target and the FIFO as they were, and write nothing.
set -u
cli=$1; dir=$2/special_outputs
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$dir" && mkdir -p "$dir" && cd "$dir" || exit 1
echo keep > target.bvh
ln -s target.bvh link.bvh
ln -s /proc/self/fd/1 stdout.glb
mkfifo fifo.bvh fifo.mp4 fifo.state
expect() {  # expect REGEX COMMAND...
  local regex=$1; shift
  local out rc
  out=$(timeout 60 "$cli" "$@" 2>&1 </dev/null); rc=$?
  [ "$rc" = 2 ] || fail "$*: exit $rc, expected 2; output: $out"
  echo "$out" | grep -Eq -- "$regex" || fail "$*: output does not match /$regex/: $out"
  echo "ok: $*: $(echo "$out" | tail -1)"
}
expect "--out: link\.bvh: is a symbolic link" export-bvh --style angry --seconds 1 --out link.bvh
expect "--out: stdout\.glb: is a symbolic link" export-gltf --style angry --seconds 1 --out stdout.glb
expect "--out: fifo\.bvh: is a FIFO" export-bvh --style angry --seconds 1 --out fifo.bvh
expect "--out: -: writing to standard output is not supported" export-bvh --style angry --seconds 1 --out -
expect "--out: /dev/null: is a character device" export-bvh --style angry --seconds 1 --out /dev/null
expect "--metrics: link\.bvh: is a symbolic link" simulate --seconds 0.1 --metrics link.bvh
expect "--out: fifo\.state: is a FIFO" simulate --seconds 0.1 --out fifo.state
expect "--video: fifo\.mp4: is a FIFO" render --frames 1 --width 64 --height 36 --video fifo.mp4
[ "$(cat target.bvh)" = keep ] || fail "the link's target changed"
[ -L link.bvh ] && [ -L stdout.glb ] || fail "a link was replaced"
for f in fifo.bvh fifo.mp4 fifo.state; do [ -p "$f" ] || fail "$f is no longer a FIFO"; done
left=$(ls -A | sort | tr '\n' ' ')
[ "$left" = "fifo.bvh fifo.mp4 fifo.state link.bvh stdout.glb target.bvh " ] || fail "files left: $left"
echo "ok: nothing replaced, nothing written"
