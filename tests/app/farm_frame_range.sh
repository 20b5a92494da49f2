#!/usr/bin/env bash
# tools/farm/frame-range: for many (COUNT, FRAMES) the COUNT shares are contiguous, in order,
# cover 0 .. FRAMES-1 exactly once and differ in size by at most one; bad arguments exit 2 with
# a line naming the argument.
set -u
fr=$1
fail() { echo "FAIL: $*"; exit 1; }
for frames in 1 2 3 7 10 90 601 1000000; do
  for count in 1 2 3 4 7 8 13 64; do
    [ "$count" -le "$frames" ] || continue
    next=0 small=$frames big=0
    for ((i = 0; i < count; i++)); do
      r=$("$fr" "$i" "$count" "$frames") || fail "frame-range $i $count $frames exited $?"
      a=${r%:*} b=${r#*:}
      [ "$a" -eq "$next" ] || fail "share $i of $count over $frames starts at $a, expected $next"
      [ "$b" -gt "$a" ] || fail "share $i of $count over $frames is empty ($r)"
      n=$((b - a)); [ $n -lt $small ] && small=$n; [ $n -gt $big ] && big=$n
      next=$b
    done
    [ "$next" -eq "$frames" ] || fail "$count shares over $frames end at $next"
    [ $((big - small)) -le 1 ] || fail "$count shares over $frames range from $small to $big frames"
  done
done
[ "$("$fr" 3 4 10)" = "7:10" ] || fail "frame-range 3 4 10 is not 7:10"
expect_bad() {
  local regex=$1; shift
  out=$("$fr" "$@" 2>&1); rc=$?
  [ $rc -eq 2 ] || fail "frame-range $* exited $rc, expected 2 ($out)"
  echo "$out" | grep -Eq -- "$regex" || fail "frame-range $*: '$out' does not match /$regex/"
}
expect_bad "INDEX 4 is not below COUNT 4" 4 4 10
expect_bad "COUNT must be at least 1" 0 0 10
expect_bad "COUNT 11 is more than FRAMES 10" 0 11 10
expect_bad "INDEX must be a whole number.*'-1'" -1 4 10
expect_bad "FRAMES must be a whole number.*'1e3'" 0 4 1e3
expect_bad "usage" 1 2
echo "ok: frame-range shares partition every tested sequence"
