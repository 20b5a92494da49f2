#!/usr/bin/env bash
# learn_bad_inputs.sh CROWDSYNTH CORPUS SCRATCH: runs `crowdsynth learn` on every config listed in
# CORPUS/EXPECTED.txt (config, file, text, defect; tab-separated) and passes when each one exits
# with code 2, prints exactly one "crowdsynth: error:" line, that line contains the text and starts
# with the file after the prefix, and no model file (or temporary) is left in SCRATCH.
set -u
cli=$1; corpus=$2; scratch=$3
rm -rf "$scratch"; mkdir -p "$scratch"
failed=0; count=0
while IFS=$'\t' read -r config file text defect; do
  case "$config" in ''|'#'*) continue ;; esac
  count=$((count + 1))
  out=$("$cli" learn --config "$corpus/$config" --mocap "$corpus" --out "$scratch/${config%.json}.csm" 2>&1 </dev/null)
  rc=$?
  errors=$(printf '%s\n' "$out" | grep -c '^crowdsynth: error: ')
  line=$(printf '%s\n' "$out" | grep '^crowdsynth: error: ')
  why=""
  [ "$rc" = 2 ] || why="exit code $rc, wanted 2"
  [ -z "$why" ] && [ "$errors" != 1 ] && why="$errors error lines, wanted 1"
  [ -z "$why" ] && case "$line" in "crowdsynth: error: $corpus/$file:"*) ;; *) why="error does not start with $corpus/$file:" ;; esac
  [ -z "$why" ] && ! printf '%s' "$line" | grep -qF -- "$text" && why="error does not contain: $text"
  [ -z "$why" ] && [ -n "$(ls -A "$scratch")" ] && why="left files behind: $(ls -A "$scratch")"
  if [ -n "$why" ]; then
    failed=$((failed + 1)); echo "FAIL $config ($defect): $why"; echo "$out" | sed 's/^/    /'
  fi
done < "$corpus/EXPECTED.txt"
if [ "$count" -lt 30 ]; then echo "only $count configs listed in $corpus/EXPECTED.txt"; exit 1; fi
if [ "$failed" -gt 0 ]; then echo "$failed of $count bad configs not rejected as expected"; exit 1; fi
echo "ok: $count bad configs rejected with exit code 2, one error line each, no model file"
