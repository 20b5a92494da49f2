#!/usr/bin/env bash
# k8s_job_schema.sh MANIFEST: the Kubernetes Indexed Job against the batch/v1 Job schema
# (k8s_job_schema.js), when node and the npm packages kubernetes-models and yaml are installed,
# in the project's .npm-tools/ (tools/setup) or found through NODE_PATH. Offline: no cluster.
# Exits 77 (skipped) when any is missing; 1 when the manifest is refused.
set -u
here=$(cd "$(dirname "$0")" && pwd)
local_modules="$here/../../.npm-tools/node_modules"
[ -d "$local_modules" ] && export NODE_PATH="$local_modules${NODE_PATH:+:$NODE_PATH}"
for module in kubernetes-models/batch/v1/Job yaml; do
  if ! command -v node >/dev/null || ! node -e "require.resolve('$module')" 2>/dev/null; then
    echo "skipped: node or the npm package ${module%%/*} (on NODE_PATH) is not installed"
    exit 77
  fi
done
exec node "$here/k8s_job_schema.js" "$@"
