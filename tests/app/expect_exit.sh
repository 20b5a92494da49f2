#!/usr/bin/env bash
# expect_exit.sh CODE REGEX [--env K=V ...] -- COMMAND...: runs COMMAND and passes when it exits
# with CODE and its combined output matches the extended regex REGEX.
set -u
code=$1; regex=$2; shift 2
envs=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do envs+=("$1"); shift; done
shift
out=$(env "${envs[@]}" "$@" 2>&1 </dev/null); rc=$?
if [ "$rc" != "$code" ]; then echo "expected exit code $code, got $rc; output:"; echo "$out"; exit 1; fi
if ! echo "$out" | grep -Eq -- "$regex"; then echo "output does not match /$regex/:"; echo "$out"; exit 1; fi
echo "ok: exit $rc, output matches /$regex/"
