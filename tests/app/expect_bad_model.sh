#!/usr/bin/env bash
# expect_bad_model.sh CLI MODEL TEXT SCRATCH: `CLI render --model MODEL --out SCRATCH/out` must
# exit 2 with exactly one output line, "crowdsynth: error: MODEL: ..." containing TEXT (fixed
# string), and must not create SCRATCH/out.
set -u
cli=$1; model=$2; text=$3; scratch=$4
rm -rf "$scratch"; mkdir -p "$scratch"
out=$("$cli" render --model "$model" --frames 1 --width 64 --height 64 --out "$scratch/out" 2>&1 </dev/null); rc=$?
fail() { echo "$1; output:"; echo "$out"; exit 1; }
[ "$rc" = 2 ] || fail "expected exit code 2, got $rc"
[ "$(printf '%s\n' "$out" | wc -l)" = 1 ] || fail "expected one line of output"
case "$out" in "crowdsynth: error: $model: "*) ;; *) fail "the message does not start with 'crowdsynth: error: $model: '" ;; esac
printf '%s' "$out" | grep -qF -- "$text" || fail "the message does not contain '$text'"
[ ! -e "$scratch/out" ] || fail "$scratch/out was created"
echo "ok: $out"
