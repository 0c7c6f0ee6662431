#!/usr/bin/env bash
# Run every shipped experiment into records/experiments/<name>/ (resumable: an interrupted one
# continues), then regenerate docs/results/experiments.md from the results.  Usage (from the repo root):
#   scripts/run_experiments.sh [--workers N] [NAME ...]
set -euo pipefail
cd "$(dirname "$0")/.."
NEURODSL=${NEURODSL:-.venv/bin/neurodsl}
workers=2
names=()
while [ $# -gt 0 ]; do
  case "$1" in
    --workers) workers="$2"; shift 2 ;;
    *) names+=("$1"); shift ;;
  esac
done
[ ${#names[@]} -gt 0 ] || names=($(ls protocols/*.yaml | xargs -n1 basename | sed 's/\.yaml$//'))
start=$(date +%s)
for n in "${names[@]}"; do
  out="records/experiments/$n"
  resume=()
  [ -f "$out/runs.jsonl" ] && resume=(--resume)
  t0=$(date +%s)
  "$NEURODSL" experiment run "$n" --out "$out" --workers "$workers" "${resume[@]}" --no-progress > /dev/null
  echo "$n: $(( $(date +%s) - t0 )) s"
done
echo "all: $(( $(date +%s) - start )) s"
"$NEURODSL" experiment docs records/experiments/* -o docs/results/experiments.md --force --summary-in docs/results/walking.md
