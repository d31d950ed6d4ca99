#!/usr/bin/env bash
# Runs scripts/reproduce-pugh2005 --quick against an existing build and checks
# that every run succeeded and that the report holds every table and figure.
set -euo pipefail
src=$1
build=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

NOISEBENCH_SKIP_BUILD=1 NOISEBENCH_BUILD_DIR=$build "$src/scripts/reproduce-pugh2005" --quick --out "$out" --jobs 2

check_store() {  # dir, expected runs
  local dir=$1 expected=$2
  [[ -f $dir/runs.jsonl ]] || fail "$dir/runs.jsonl missing"
  local n ok
  n=$(wc -l < "$dir/runs.jsonl")
  ok=$(jq -r 'select(.status == "ok") | .status' "$dir/runs.jsonl" | wc -l)
  [[ $n -eq $expected ]] || fail "$dir: $n runs, expected $expected"
  [[ $ok -eq $expected ]] || fail "$dir: only $ok of $n runs ok"
}
check_store "$out/pugh2005-functions-quick" $((4 * 6 * 5 * 2))
check_store "$out/pugh2005-robots-quick" $((3 * 5 * 2))
# The robot task records the final population's mean believed performance.
jq -e 'select(.population_mean == null)' "$out/pugh2005-robots-quick/runs.jsonl" >/dev/null \
  && fail "robot runs without population_mean"

[[ -f $out/report/index.html ]] || fail "report/index.html missing"
for part in functions robots; do
  dir=$out/report/$part
  [[ -f $dir/index.html && -f $dir/report.md ]] || fail "$part: index.html or report.md missing"
  grep -q "href=\"$part/index.html\"" "$out/report/index.html" || fail "index does not link $part"
  for alg in GA GAmin PSO PSOmin PSOavg; do
    grep -q "$alg" "$dir/report.md" || fail "$part: no column for $alg"
  done
  svgs=$(find "$dir" -name '*.svg' -size +0 | wc -l)
  pngs=$(find "$dir" -name '*.png' -size +0 | wc -l)
  [[ $svgs -ge 2 && $pngs -ge 2 ]] || fail "$part: only $svgs SVG and $pngs PNG figures"
done
for problem in sphere rosenbrock rastrigin griewank; do
  grep -q "$problem" "$out/report/functions/report.md" || fail "functions: no table for $problem"
done
# The paper's Tables 3-6 beside ours: 4 functions x 6 noise levels x 5 algorithms.
pvo=$out/report/paper-vs-ours
[[ -f $pvo/paper-vs-ours.html && -f $pvo/distance.md ]] || fail "paper-vs-ours view missing"
grep -q 'href="paper-vs-ours/paper-vs-ours.html"' "$out/report/index.html" || fail "index does not link paper vs ours"
cells=$(grep -o 'class="\(far\|near\|na\)"' "$pvo/paper-vs-ours.html" | wc -l)
[[ $cells -eq 120 ]] || fail "paper vs ours: $cells cells, expected 120"
echo "reproduction report complete: $(find "$out/report" -type f | wc -l) files"
