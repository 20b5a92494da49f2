#!/usr/bin/env bash
# small_disk.sh MODE CODE REGEX FILE -- COMMAND...: mounts a tmpfs at a fresh folder D in a private
# mount namespace (unshare -rm; MODE full: 8 KiB, ro: read-only), runs COMMAND with --out D/FILE
# appended, and passes when it exits with CODE, its output matches the extended regex REGEX and D
# is left empty (no partial file, no temporary). Exits 77 (skipped) where no namespace or tmpfs
# can be made. Issue 18: a full disk under export-bvh/export-gltf, simulate --out on a read-only
# mount.
set -u
mode=$1 code=$2 regex=$3 file=$4
shift 5
unshare -rm true 2>/dev/null || { echo "SKIP: cannot make a private mount namespace (unshare -rm)"; exit 77; }
d=$(mktemp -d)
trap 'rmdir "$d" 2>/dev/null' EXIT
case $mode in
  full) opts=size=8k ;;
  ro) opts=ro ;;
  *) echo "unknown mode $mode"; exit 1 ;;
esac
unshare -rm bash -c '
  set -u; d=$1 opts=$2 code=$3 regex=$4 file=$5; shift 5
  mount -t tmpfs -o "$opts" tmpfs "$d" || { echo "SKIP: tmpfs mount refused"; exit 77; }
  out=$("$@" --out "$d/$file" 2>&1 </dev/null); rc=$?
  echo "$out"
  [ "$rc" = "$code" ] || { echo "FAIL: exit code $rc, expected $code"; exit 1; }
  echo "$out" | grep -Eq -- "$regex" || { echo "FAIL: output does not match /$regex/"; exit 1; }
  left=$(ls -A "$d")
  [ -z "$left" ] || { echo "FAIL: left behind: $left"; exit 1; }
  echo "ok: exit $rc, output matches, nothing left"
' small-disk "$d" "$opts" "$code" "$regex" "$file" "$@"
