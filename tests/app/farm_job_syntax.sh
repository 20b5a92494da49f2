#!/usr/bin/env bash
# The farm's job files parse: every shell script with bash -n, and the Kubernetes manifest with
# python3's yaml (exit 77, skipped, where PyYAML is missing) as an Indexed Job whose pods run
# render-share with JOB_COMPLETION_INDEX and completions == parallelism == the COUNT it passes.
set -euo pipefail
farm=$1
for f in "$farm"/frame-range "$farm"/render-share "$farm"/render-array.sbatch; do bash -n "$f"; done
grep -q '^#SBATCH --job-name=' "$farm/render-array.sbatch"
grep -q 'render-share" "\$SLURM_ARRAY_TASK_ID" "\$SLURM_ARRAY_TASK_COUNT"' "$farm/render-array.sbatch"
python3 -c 'import yaml' 2>/dev/null || { echo "PyYAML missing: manifest not checked"; exit 77; }
python3 - "$farm/render-indexed-job.yaml" <<'PY'
import sys, yaml
job = yaml.safe_load(open(sys.argv[1]))
assert job["apiVersion"] == "batch/v1" and job["kind"] == "Job", job.get("kind")
spec = job["spec"]
assert spec["completionMode"] == "Indexed"
pod = spec["template"]["spec"]
assert pod["restartPolicy"] == "Never"
c = pod["containers"][0]
env = {e["name"]: e["value"] for e in c["env"]}
assert int(env["COUNT"]) == spec["completions"] == spec["parallelism"], (env, spec["completions"])
script = " ".join(c["args"])
assert '"$JOB_COMPLETION_INDEX" "$COUNT" "$FRAMES"' in script and "render-share" in script, script
mounts = {m["name"] for m in c["volumeMounts"]}
assert mounts <= {v["name"] for v in pod["volumes"]}, mounts
print("ok: Indexed Job manifest")
PY
