#!/usr/bin/env bash
# scripts/compare-runs: identical stores pass whatever the line order and the
# wall times; a changed value, a changed trace, a missing run fail with 1;
# bad arguments give 2 with a one-line message.
set -euo pipefail
root=$1
cmp_runs=$root/scripts/compare-runs
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

mkdir -p "$tmp/a/traces" "$tmp/b/traces"
cat > "$tmp/a/runs.jsonl" <<'JSON'
{"cell":0,"run":0,"seed":1,"status":"ok","value":0.5,"believed":0.4,"wall_s":1.25}
{"cell":0,"run":1,"seed":2,"status":"ok","value":0.25,"believed":0.2,"wall_s":1.5}
{"cell":1,"run":0,"seed":3,"status":"ok","value":0.125,"believed":0.1,"wall_s":2.0}
JSON
# The same runs in another order, other wall times.
cat > "$tmp/b/runs.jsonl" <<'JSON'
{"cell":1,"run":0,"seed":3,"status":"ok","value":0.125,"believed":0.1,"wall_s":9.0}
{"cell":0,"run":0,"seed":1,"status":"ok","value":0.5,"believed":0.4,"wall_s":0.5}
{"cell":0,"run":1,"seed":2,"status":"ok","value":0.25,"believed":0.2,"wall_s":3.5}
JSON
printf 'iteration,evaluations\n0,20\n' > "$tmp/a/traces/c0000_r0000.csv"
cp "$tmp/a/traces/c0000_r0000.csv" "$tmp/b/traces/"

"$cmp_runs" "$tmp/a" "$tmp/b" 2> "$tmp/out" || fail "identical stores reported different: $(cat "$tmp/out")"
grep -q "identical (3 runs" "$tmp/out" || fail "no summary: $(cat "$tmp/out")"

# One value differs in the last bit.
sed 's/"value":0.125/"value":0.12500000000000003/' "$tmp/b/runs.jsonl" > "$tmp/b2" && mv "$tmp/b2" "$tmp/b/runs.jsonl"
set +e
"$cmp_runs" "$tmp/a" "$tmp/b" 2> "$tmp/out"
rc=$?
set -e
[[ $rc -eq 1 ]] || fail "a changed value must exit 1, got $rc"
grep -q "runs differ" "$tmp/out" || fail "no message for a changed value: $(cat "$tmp/out")"
cp "$tmp/a/runs.jsonl" "$tmp/b/runs.jsonl"

# A trace differs.
printf 'iteration,evaluations\n0,21\n' > "$tmp/b/traces/c0000_r0000.csv"
set +e
"$cmp_runs" "$tmp/a" "$tmp/b" 2> "$tmp/out"
rc=$?
set -e
[[ $rc -eq 1 ]] || fail "a changed trace must exit 1, got $rc"
grep -q "traces differ" "$tmp/out" || fail "no message for a changed trace: $(cat "$tmp/out")"
cp "$tmp/a/traces/c0000_r0000.csv" "$tmp/b/traces/"

# A run missing.
head -n 2 "$tmp/a/runs.jsonl" > "$tmp/b/runs.jsonl"
set +e
"$cmp_runs" "$tmp/a" "$tmp/b" 2> "$tmp/out"
rc=$?
set -e
[[ $rc -eq 1 ]] || fail "a missing run must exit 1, got $rc"

# Usage errors: exit 2, one line.
set +e
"$cmp_runs" "$tmp/a" 2> "$tmp/out"
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "one argument must exit 2, got $rc"
[[ $(wc -l < "$tmp/out") -eq 1 ]] || fail "usage message must be one line: $(cat "$tmp/out")"
set +e
"$cmp_runs" "$tmp/a" "$tmp/nowhere" 2> "$tmp/out"
rc=$?
set -e
[[ $rc -eq 2 ]] || fail "a missing store must exit 2, got $rc"
grep -q "compare-runs: results must contain runs.jsonl, got" "$tmp/out" || fail "message: $(cat "$tmp/out")"
echo "compare-runs: all checks passed"
