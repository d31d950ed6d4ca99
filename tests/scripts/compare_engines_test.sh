#!/usr/bin/env bash
# scripts/compare-engines on a small robot store: the re-assessment prints one
# line per problem with finite figures, twice the same for the same store; the
# cell-by-cell comparison of a lanes store against an exact one lists every
# cell with p-values in [0, 1]; bad arguments give 2 with a one-line message.
set -euo pipefail
root=$1
build=$2
export NOISEBENCH_BUILD_DIR=$build
script=$root/scripts/compare-engines
nb=$build/bin/noisebench
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

for engine in lanes exact; do
  cat > "$tmp/$engine.json" <<JSON
{ "name": "engines-$engine", "seed": 3, "runs": 3, "budget": { "evaluations": 120 },
  "problems": [ { "plugin": "khepera", "sweep": { "scenario": [1, 2] },
                  "params": { "steps": 40, "engine": "$engine" } } ],
  "optimizers": [ { "label": "PSO", "plugin": "pso", "params": { "swarm_size": 20 } } ],
  "assessment": { "mode": "reevaluate", "selection_samples": 2, "final_samples": 3 } }
JSON
  "$nb" --quiet run "$tmp/$engine.json" --out "$tmp/$engine" > /dev/null
done

"$script" "$tmp/lanes" --episodes 4 > "$tmp/out" || fail "compare-engines exited with $?"
[[ $(grep -c '^khepera(scenario=[12])  *3 ' "$tmp/out") -eq 2 ]] || fail "not one line per problem: $(cat "$tmp/out")"
grep -qi 'nan\|inf' "$tmp/out" && fail "a figure is not finite: $(cat "$tmp/out")"
"$script" "$tmp/lanes" --episodes 4 > "$tmp/again"
cmp -s "$tmp/out" "$tmp/again" || fail "the same store gave other figures"

"$script" "$tmp/lanes" "$tmp/exact" --episodes 2 > "$tmp/both" || fail "comparison exited with $?"
cells=$(awk '/^khepera\(scenario=[12]\)\|none\|PSO /' "$tmp/both" | wc -l)
[[ $cells -eq 2 ]] || fail "not one line per cell: $(cat "$tmp/both")"
awk '/\|none\|PSO / { if ($5 < 0 || $5 > 1 || $6 < 0 || $6 > 1) bad = 1 } END { exit bad }' "$tmp/both" \
  || fail "a p-value outside [0, 1]: $(cat "$tmp/both")"

expect_usage() {  # message-fragment args...
  local want=$1 rc
  shift
  set +e
  "$script" "$@" > /dev/null 2> "$tmp/err"
  rc=$?
  set -e
  [[ $rc -eq 2 ]] || fail "compare-engines $* must exit 2, got $rc"
  [[ $(wc -l < "$tmp/err") -eq 1 ]] || fail "compare-engines $*: not one line: $(cat "$tmp/err")"
  grep -q -- "$want" "$tmp/err" || fail "compare-engines $*: no '$want' in: $(cat "$tmp/err")"
}
expect_usage "must hold runs.jsonl" "$tmp/missing"
expect_usage "--episodes must be >= 1" "$tmp/lanes" --episodes 0
mkdir -p "$tmp/sphere"
cat > "$tmp/sphere.json" <<'JSON'
{ "name": "not-robots", "seed": 1, "runs": 1, "budget": { "evaluations": 40 },
  "problems": [ { "plugin": "sphere", "params": { "dimension": 2 } } ],
  "optimizers": [ { "plugin": "random_search" } ] }
JSON
"$nb" --quiet run "$tmp/sphere.json" --out "$tmp/sphere" > /dev/null
expect_usage "no ok run of a khepera cell" "$tmp/sphere"
expect_usage "unrecognized arguments" "$tmp/lanes" --bogus
mkdir -p "$tmp/broken"
cp "$tmp/lanes/cells.json" "$tmp/broken/"
echo '{not json' > "$tmp/broken/runs.jsonl"
expect_usage "cannot read the store" "$tmp/broken"
# A bad second store is refused before the first is assessed again.
expect_usage "cannot read the store" "$tmp/lanes" "$tmp/broken"
echo "compare-engines: all checks passed"
