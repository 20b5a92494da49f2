#!/usr/bin/env bash
# expect_bad_view_script.sh CLI SCRIPT LINE TEXT SCRATCH: `CLI view --frames 100 --script SCRIPT
# --screenshot SCRATCH/view.png --state-out SCRATCH/state.json` with DISPLAY and WAYLAND_DISPLAY
# empty must exit 2 (not 1, "cannot open a window": the script is checked before any window)
# with exactly one output line, "crowdsynth: error: SCRIPT:LINE: ..." ("SCRIPT: ..." for LINE 0)
# containing TEXT (fixed string), and must create neither output file.
set -u
cli=$1; script=$2; line=$3; text=$4; scratch=$5
rm -rf "$scratch"; mkdir -p "$scratch"
out=$(env DISPLAY= WAYLAND_DISPLAY= "$cli" view --frames 100 --script "$script" --screenshot "$scratch/view.png" \
  --state-out "$scratch/state.json" 2>&1 </dev/null); rc=$?
fail() { echo "$1; output:"; echo "$out"; exit 1; }
[ "$rc" = 2 ] || fail "expected exit code 2, got $rc"
[ "$(printf '%s\n' "$out" | wc -l)" = 1 ] || fail "expected one line of output"
prefix="crowdsynth: error: $script:$line: "
[ "$line" = 0 ] && prefix="crowdsynth: error: $script: "
case "$out" in "$prefix"*) ;; *) fail "the message does not start with '$prefix'" ;; esac
printf '%s' "$out" | grep -qF -- "$text" || fail "the message does not contain '$text'"
[ ! -e "$scratch/view.png" ] || fail "$scratch/view.png was created"
[ ! -e "$scratch/state.json" ] || fail "$scratch/state.json was created"
echo "ok: $out"
