#!/usr/bin/env bash
# The ablation of the 2005 reproduction (examples/pugh2005/ablation.json):
# the full matrix validates, a reduced version (1 run per cell, budgets
# 400 evaluations, two noise levels) runs, and scripts/pugh2005-compare ranks
# every variant and writes the paper-vs-ours view with every cell of
# Tables 3-6.
set -euo pipefail
src=$1
build=$2
nb=$build/bin/noisebench
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$nb" --quiet validate "$src/examples/pugh2005/ablation.json" >/dev/null || fail "ablation.json does not validate"

jq '.name += "-quick" | .runs = 1 | .budget.evaluations = 400 | .noise[0].sweep.sigma = [0, 1]' "$src/examples/pugh2005/ablation.json" > "$out/ablation.quick.json"
"$nb" --quiet run "$out/ablation.quick.json" --out "$out/store" --jobs 2 || fail "the reduced ablation failed"

optimizers=$(jq '.optimizers | map(if .sweep then (.sweep | to_entries[0].value | length) else 1 end) | add' \
  "$src/examples/pugh2005/ablation.json")
problems=$(jq '.problems | length' "$src/examples/pugh2005/ablation.json")
runs=$(wc -l < "$out/store/runs.jsonl")
[[ $runs -eq $((problems * 2 * optimizers)) ]] || fail "$runs runs, expected $((problems * 2 * optimizers))"

"$src/scripts/pugh2005-compare" "$out/store" --out "$out/compare" --variant default
for f in paper-vs-ours.md paper-vs-ours.html distance.md distance.csv; do
  [[ -s $out/compare/$f ]] || fail "$f missing or empty"
done
# One ranking row per variant: GA variants and PSO variants share "default".
variants=$(jq -r '.optimizers[] | .label | sub("^[^ ]+ "; "")' "$src/examples/pugh2005/ablation.json" | sort -u | wc -l)
rows=$(tail -n +2 "$out/compare/distance.csv" | wc -l)
[[ $rows -ge $variants ]] || fail "distance.csv ranks $rows variants, expected at least $variants"
grep -q '^"default",[0-9.]*,[0-9]*,[0-9]*,[0-9.]*,' "$out/compare/distance.csv" || fail "default lacks a distance"
# The paper's value beside ours in every cell we ran, and a dash elsewhere.
grep -q '| 0 | 0.02 / ' "$out/compare/paper-vs-ours.md" || fail "sphere sigma 0 GA cell missing"
cells=$(grep -o 'class="\(far\|near\|na\)"' "$out/compare/paper-vs-ours.html" | wc -l)
[[ $cells -eq $((problems * 2 * 5)) ]] || fail "$cells coloured cells, expected $((problems * 2 * 5))"
# Bad input: one line, exit 2.
if msg=$("$src/scripts/pugh2005-compare" "$out/store" --variant nonesuch 2>&1); then fail "unknown variant accepted"; fi
[[ $msg == "pugh2005-compare: --variant must be one of "*", got 'nonesuch'" ]] || fail "message: $msg"
set +e
"$src/scripts/pugh2005-compare" "$out/nowhere" >/dev/null 2>&1
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "missing directory: exit $rc, expected 2"
echo "ablation: $runs runs, $rows variants ranked"
