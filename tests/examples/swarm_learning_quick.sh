#!/usr/bin/env bash
# examples/swarm-learning.json reduced (N = 2 and 4, one run per cell, short
# episodes, 320 evaluations), run end to end with the built runner, then
# scripts/swarm-learning-report: every run ok, the proximity runs report
# their neighbours from a published graph, and the page holds its tables and
# figures.
set -euo pipefail
src=$1
build=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

jq '.runs = 1 | .budget.evaluations = 320 | .problems[0].params.steps = 40 | .problems[0].sweep.robots = [2, 4]' \
  "$src/examples/swarm-learning.json" > "$out/matrix.json"
"$build/bin/noisebench" run "$out/matrix.json" --out "$out/results" --jobs 2 --quiet >/dev/null

runs=$out/results/runs.jsonl
[[ $(wc -l < "$runs") -eq 12 ]] || fail "expected 12 runs, got $(wc -l < "$runs")"
[[ $(jq -r 'select(.status == "ok") | .run' "$runs" | wc -l) -eq 12 ]] || fail "some runs not ok"
prox=$(jq -r 'select(.optimizer | endswith("proximity")) | .message' "$runs")
[[ $(grep -c "distinct neighbours per particle per move" <<<"$prox") -eq 4 ]] || fail "proximity messages: $prox"
grep -q "fallback" <<<"$prox" && fail "a proximity run fell back to the ring: $prox"

python3 "$src/scripts/swarm-learning-report" "$out/results" --out "$out/page" >/dev/null
page=$out/page/swarm.md
for heading in "## Final assessed performance" "## Simulated time of the learning" "## Neighbours under \`proximity\`"; do
  grep -qF "$heading" "$page" || fail "$page lacks '$heading'"
done
# N = 4: 320 evaluations of a 16-particle swarm are 80 episodes, speed-up 4.
grep -qE '^\| 4 \| PSO-ring \| 320 \| 80 \| [0-9.]+ \| 4\.00 \|' "$page" || fail "simulated-time row for N = 4 missing"
if command -v gnuplot >/dev/null; then
  for f in final curves neighbours; do [[ -s $out/page/$f.png ]] || fail "$f.png missing"; done
fi
echo "swarm-learning quick: ok"
