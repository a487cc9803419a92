#!/usr/bin/env bash
# vkspline_bench's --benchmark_out is written atomically (bench/atomic_out.hpp): a run that
# fails or is interrupted (SIGTERM) leaves the previous JSON file as it was and no temporary file beside
# it; a run that finishes replaces it with a whole JSON file.
#
#   tests/bench/bench_out_test.sh PATH/TO/vkspline_bench
set -uo pipefail
bench=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
previous='{"previous": "run"}'
fails=0
check() {  # NAME CONDITION...
  local name=$1
  shift
  if "$@"; then echo "ok: $name"; else echo "FAIL: $name"; fails=$((fails + 1)); fi
}
intact() { [[ "$(cat "$work/bench.json")" == "$previous" ]]; }
no_temporary() { [[ -z "$(find "$work" -name '.bench.json.*')" ]]; }

# A mistake on the command line (exit 1 after the temporary file was made).
printf '%s' "$previous" >"$work/bench.json"
"$bench" --benchmark_out="$work/bench.json" --no-such-flag >/dev/null 2>&1
status=$?
check "a refused command line exits 1 (got $status)" test "$status" -eq 1
check "a refused command line leaves the previous file" intact
check "a refused command line leaves no temporary file" no_temporary

# SIGTERM (what `timeout` sends; a background job of a script ignores SIGINT) in the middle of
# the CPU runs: once the temporary file exists and a run has started.
"$bench" --quick --benchmark_filter='^cpu_(reference|fast|memset)/' \
  --benchmark_out="$work/bench.json" --benchmark_out_format=json >"$work/stdout" 2>&1 &
pid=$!
for _ in $(seq 1 300); do
  [[ -n "$(find "$work" -name '.bench.json.*')" ]] && grep -q 'cpu_' "$work/stdout" && break
  sleep 0.1
done
check "the run writes through a temporary file beside the destination" \
  test -n "$(find "$work" -name '.bench.json.*')"
kill -TERM "$pid"
wait "$pid"
status=$?
check "an interrupted run ends by SIGTERM (status 143, got $status)" test "$status" -eq 143
check "an interrupted run leaves the previous file" intact
check "an interrupted run leaves no temporary file" no_temporary

# A run that finishes replaces the file with the whole JSON.
"$bench" --quick --benchmark_filter='^cpu_memset/any/100x16/' \
  --benchmark_out="$work/bench.json" --benchmark_out_format=json >/dev/null 2>&1
status=$?
check "a finished run exits 0 (got $status)" test "$status" -eq 0
check "a finished run writes the whole JSON" \
  /usr/bin/python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); sys.exit(0 if d["benchmarks"] else 1)' \
  "$work/bench.json"
check "a finished run leaves no temporary file" no_temporary

# Listing the benchmarks writes no results: the file stays.
printf '%s' "$previous" >"$work/bench.json"
"$bench" --quick --benchmark_list_tests --benchmark_out="$work/bench.json" >/dev/null 2>&1
check "listing the benchmarks leaves the previous file" intact
check "listing the benchmarks leaves no temporary file" no_temporary

echo "$((13 - fails)) passed, $fails failed"
[[ $fails -eq 0 ]]
