#!/usr/bin/env bash
# Slurm job array: renders a recorded crowd (`crowdsynth simulate --out STATE`) as COUNT shares.
#   sbatch --array=0-$((COUNT-1)) tools/farm/render-array.sbatch STATE OUT FRAMES [RENDER OPTIONS...]
# e.g. 600 frames on 8 nodes:
#   sbatch --array=0-7 tools/farm/render-array.sbatch shots/march.state shots/march 600 --width 1920 --height 1080
# COUNT is the array's size (SLURM_ARRAY_TASK_COUNT); task SLURM_ARRAY_TASK_ID renders the frames
# tools/farm/frame-range gives it, into OUT on a shared file system. A failed task is rerun alone
# (sbatch --array=3 ... with --resume appended); its frames are byte-identical to a single run's.
#SBATCH --job-name=crowdsynth-render
#SBATCH --cpus-per-task=4
#SBATCH --output=crowdsynth-render-%A_%a.log
set -euo pipefail
[ $# -ge 3 ] || { echo "render-array.sbatch: usage: sbatch --array=0-N render-array.sbatch STATE OUT FRAMES [RENDER OPTIONS...]" >&2; exit 2; }
: "${SLURM_ARRAY_TASK_ID:?not running in a Slurm job array (submit with sbatch --array=0-N)}"
: "${SLURM_ARRAY_TASK_COUNT:?SLURM_ARRAY_TASK_COUNT is unset (Slurm 18.08 or later sets it)}"
state=$1 out=$2 frames=$3
shift 3
# sbatch copies this script to a spool folder: find render-share next to the submitted file.
farm=${CROWDSYNTH_FARM:-${SLURM_SUBMIT_DIR:-.}/tools/farm}
exec "$farm/render-share" "$SLURM_ARRAY_TASK_ID" "$SLURM_ARRAY_TASK_COUNT" "$frames" "$state" "$out" \
  --png-threads "${SLURM_CPUS_PER_TASK:-2}" "$@"
