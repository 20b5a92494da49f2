#!/usr/bin/env bash
# The Slurm path of the render farm on a real scheduler: starts a single-node Slurm cluster on
# localhost (munged with a generated key, slurmctld and slurmd, a generated slurm.conf; every
# file in a temporary folder, no system configuration read or written, free ports), records a
# scene (simulate --out), submits tools/farm/render-array.sbatch as a 4-task job array from the
# repository root, waits for it (with a timeout) and checks that every frame is byte-identical to
# a plain `render --scene`, that each task ended COMPLETED with exit code 0 and that each wrote
# the share tools/farm/frame-range gives it. Prints how long the cluster took to start and the
# array to run. The daemons are stopped on every exit (the trap below), a running array first
# cancelled.
# Skipped (exit 77) where the daemons cannot be started: not root (slurmd launches the jobs), or
# Slurm or MUNGE not installed (tools/setup installs slurm-wlm and munge).
# Usage: farm_slurm.sh CROWDSYNTH SCENE SCRATCH FRAMES
set -euo pipefail
[ $# -eq 4 ] || { echo "usage: farm_slurm.sh CROWDSYNTH SCENE SCRATCH FRAMES" >&2; exit 2; }
cli=$1 scene=$2 d=$3 frames=$4
[[ $cli == */* ]] && cli=$(cd "$(dirname "$cli")" && pwd)/$(basename "$cli")
repo=$(cd "$(dirname "$0")/../.." && pwd)
tasks=4
# Seconds: the cluster's start (until the node is idle) and the whole array. Measured on 2 shared
# cores: 0.3 to 1.5 s and 6 to 8 s; the limits only catch a hang.
start_limit=30 array_limit=120

if [ "$(id -u)" -ne 0 ]; then
  echo "skipped: not root (slurmd must run as root to launch jobs)"
  exit 77
fi
for tool in mungekey munged slurmctld slurmd sbatch squeue scontrol sinfo scancel; do
  command -v "$tool" >/dev/null || {
    echo "skipped: $tool is not installed (tools/setup installs slurm-wlm and munge)"
    exit 77
  }
done

rm -rf "$d"
mkdir -p "$d"
d=$(cd "$d" && pwd)
# The cluster's folder: munged wants every folder above its socket searchable by all, and the
# key and its folder private to the user it runs as.
c=$(mktemp -d "${TMPDIR:-/tmp}/crowdsynth-slurm.XXXXXX")
chmod 711 "$c"
mkdir -m 755 "$c/run"
mkdir "$c/state" "$c/spool"
pids=() job=""
stop_cluster() {
  local rc=$?
  trap - EXIT
  if [ -n "$job" ]; then
    scancel "$job" 2>/dev/null || true
    for _ in $(seq 50); do [ -z "$(squeue -h -j "$job" 2>/dev/null)" ] && break; sleep 0.2; done
  fi
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill "${pids[i]}" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
  if [ "$rc" -ne 0 ] && [ "$rc" -ne 77 ]; then
    for log in "$c"/*.log "$d"/slurm/*.log; do
      [ -f "$log" ] && { echo "== $log"; tail -n 20 "$log"; }
    done
  fi
  rm -rf "$c"
  exit "$rc"
}
trap stop_cluster EXIT
trap 'exit 130' INT TERM HUP

# Two TCP ports nothing listens on or connects from, below Linux's ephemeral range (32768 and up)
# so that no outgoing connection takes one meanwhile.
used=" "
for table in /proc/net/tcp /proc/net/tcp6; do
  [ -r "$table" ] || continue
  while read -r _ local _; do
    [[ $local == *:* ]] && used+="$((16#${local##*:})) "
  done <"$table"
done
ports=()
while [ ${#ports[@]} -lt 2 ]; do
  p=$((20000 + RANDOM % 12000))
  [[ $used == *" $p "* ]] && continue
  used+="$p "
  ports+=("$p")
done

host=$(hostname -s)
mungekey --create --keyfile="$c/munge.key"
cat >"$c/slurm.conf" <<EOF
ClusterName=crowdsynth-test
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
AuthType=auth/munge
AuthInfo=socket=$c/run/munge.sock
StateSaveLocation=$c/state
SlurmdSpoolDir=$c/spool
SlurmctldPidFile=$c/slurmctld.pid
SlurmdPidFile=$c/slurmd.pid
SlurmctldLogFile=$c/slurmctld.log
SlurmdLogFile=$c/slurmd.log
PlugStackConfig=$c/plugstack.conf
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=render Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
: >"$c/plugstack.conf"
export SLURM_CONF=$c/slurm.conf

t0=$(date +%s%N)
munged --foreground --socket="$c/run/munge.sock" --key-file="$c/munge.key" --pid-file="$c/munged.pid" \
  --seed-file="$c/munged.seed" --log-file="$c/munged.log" >"$c/munged.out.log" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$c/run/munge.sock" ] && break; sleep 0.1; done
[ -S "$c/run/munge.sock" ] || { echo "munged did not create its socket"; exit 1; }
slurmctld -D -c >"$c/slurmctld.out.log" 2>&1 &
pids+=($!)
slurmd -D >"$c/slurmd.out.log" 2>&1 &
pids+=($!)
state=""
for _ in $(seq $((start_limit * 5))); do
  state=$(sinfo -h -N -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null || { echo "a Slurm daemon exited while starting"; exit 1; }; done
  sleep 0.2
done
[ "$state" = idle ] || { echo "the node is not idle after $start_limit s (state '$state')"; exit 1; }
t1=$(date +%s%N)

size=(--width 160 --height 96 --samples 4)
"$cli" simulate --scene "$scene" --out "$d/state.bin" --frames "$frames" --fps 30
"$cli" render --scene "$scene" --frames "$frames" "${size[@]}" --out "$d/plain"

# Submitted from the repository root as docs/farm.md says (the script finds render-share under
# $SLURM_SUBMIT_DIR/tools/farm); the tasks run in $d/slurm, where the script's own --output puts
# their logs. One CPU per task instead of the script's 4: the node may have fewer.
mkdir "$d/slurm"
export CROWDSYNTH=$cli
t2=$(date +%s%N)
job=$(cd "$repo" && sbatch --parsable --array=0-$((tasks - 1)) --cpus-per-task=1 --chdir="$d/slurm" \
  tools/farm/render-array.sbatch "$d/state.bin" "$d/slurm/frames" "$frames" "${size[@]}")
job=${job%%;*}
for _ in $(seq $((array_limit * 5))); do
  [ -z "$(squeue -h -j "$job")" ] && break
  sleep 0.2
done
[ -z "$(squeue -h -j "$job")" ] || { echo "job array $job still queued or running after $array_limit s"; exit 1; }
t3=$(date +%s%N)

# Every task COMPLETED with exit code 0, and one log per task.
records=$(scontrol -o show job "$job")
test "$(grep -c 'ArrayTaskId=' <<<"$records")" -eq "$tasks"
test "$(grep -c 'JobState=COMPLETED .*ExitCode=0:0' <<<"$records")" -eq "$tasks" ||
  { echo "not every task completed with exit code 0:"; grep -o 'ArrayTaskId=[0-9]* .*JobState=[A-Z_]*\|ExitCode=[0-9:]*' <<<"$records"; exit 1; }
for ((i = 0; i < tasks; i++)); do test -f "$d/slurm/crowdsynth-render-${job}_$i.log"; done
# Each task wrote the manifest of its own share, and together exactly the frames.
for ((i = 0; i < tasks; i++)); do
  r=$("$repo/tools/farm/frame-range" "$i" "$tasks" "$frames")
  test -f "$d/slurm/frames/render_${r%:*}_${r#*:}.json"
done
test "$(ls "$d/slurm/frames" | grep -c '^frame_[0-9]*\.png$')" -eq "$frames"
test "$(ls "$d/slurm/frames" | grep -c '^render_[0-9]*_[0-9]*\.json$')" -eq "$tasks"
for ((f = 0; f < frames; f++)); do
  name=$(printf 'frame_%05d.png' "$f")
  cmp "$d/plain/$name" "$d/slurm/frames/$name"
done
# The frames differ over time (not a comparison of identical stills).
! cmp -s "$d/plain/frame_00000.png" "$d/plain/$(printf 'frame_%05d.png' $((frames - 1)))"
ms() { echo "$((($2 - $1) / 1000000))"; }
echo "ok: Slurm job array $job ($tasks tasks) rendered $frames frames byte-identical to render --scene;" \
  "cluster start $(ms "$t0" "$t1") ms, array submit to done $(ms "$t2" "$t3") ms"
