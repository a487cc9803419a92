#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (ASan + UBSan, in build/fuzz) and runs
# each for SECONDS (default 60), one at a time, on a working copy of its seeds:
#
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]     # targets: sp track_list json nurbs
#
# The working corpus is build/fuzz/corpus/<target>: the committed seeds (tests/fuzz/corpus), the
# reproducers (tests/fuzz/regressions) and, for sp and track_list, the course files in
# ../shared/tracks-usc when present (read there, never copied into the repository); what a run
# adds stays there. A target's dictionary, tests/fuzz/<target>.dict (the JSON keys, the list
# folder's names), goes in with -dict. Each target prints its executions, coverage (cov, ft:
# libFuzzer's last line) and the inputs that crashed, hung or ran out of memory, minimized into
# build/fuzz/findings/<target>/: fix the bug, then copy the minimized file to
# tests/fuzz/regressions/<target>/ so that ctest replays it. CI does not run this script.
# Exits 1 when a target found something.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(sp track_list json nurbs)
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "usage: $0 [SECONDS] [TARGET...]" >&2; exit 2; }

if ! command -v clang++ >/dev/null; then
  if [[ $(id -u) == 0 ]]; then
    apt-get install -y clang
  else
    echo "fuzz.sh needs clang++ (libFuzzer): sudo apt-get install clang" >&2
    exit 2
  fi
fi

build=build/fuzz
usc=../shared/tracks-usc
cmake -S . -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE= \
      -DCMAKE_CXX_FLAGS="-O1 -g" -DVKSPLINE_BUILD_FUZZERS=ON -DVKSPLINE_WERROR=OFF \
      -DVKSPLINE_BUILD_GPU=OFF -DVKSPLINE_BUILD_TESTS=OFF -DVKSPLINE_BUILD_BENCH=OFF \
      -DVKSPLINE_BUILD_APPS=OFF -DVKSPLINE_BUILD_EXAMPLES=OFF -DVKSPLINE_INSTALL=OFF >/dev/null
cmake --build "$build" --target "${targets[@]/#/fuzz_}"

# The inputs' sizes: a track file of a few hundred points; the NURBS encoding's largest
# input (39 points, weights and 47 knots, each value 9 bytes) is under 2 KiB.
max_len() {
  case $1 in
    nurbs) echo 2048 ;;
    track_list) echo 1024 ;;
    *) echo 16384 ;;
  esac
}

found=0
summary=()
for target in "${targets[@]}"; do
  corpus=$build/corpus/$target
  findings=$build/findings/$target
  mkdir -p "$corpus" "$findings"
  cp -n tests/fuzz/corpus/"$target"/* "$corpus"/
  [[ -d tests/fuzz/regressions/$target ]] && cp -n tests/fuzz/regressions/"$target"/* "$corpus"/
  if [[ -d $usc ]]; then
    case $target in
      sp) cp -n "$usc"/splines/*.sp "$corpus"/ ;;
      track_list) cp -n "$usc"/track.txt "$corpus"/course_track_usc.txt ;;
    esac
  fi
  log=$build/$target.log
  echo "== $target: ${seconds}s on $(ls "$corpus" | wc -l) inputs (log: $log)"
  before=$(ls "$findings" | wc -l)
  # -fork would survive a finding and go on; one process keeps the figures simple. A finding
  # stops the run: its input goes to findings/ as crash-*, timeout-*, oom-* or leak-*.
  dict=()
  [[ -f tests/fuzz/$target.dict ]] && dict=(-dict="tests/fuzz/$target.dict")
  status=0
  nice "$build/tests/fuzz/fuzz_$target" "$corpus" -max_total_time="$seconds" -max_len="$(max_len "$target")" \
       -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512 -print_final_stats=1 "${dict[@]}" \
       -artifact_prefix="$findings/" >"$log" 2>&1 || status=$?
  final=$(grep -E "^#[0-9]+" "$log" | tail -1 || true)
  execs=$(grep -m1 "stat::number_of_executed_units" "$log" | awk "{print \$2}" || true)
  cov=$(sed -nE 's/.* cov: ([0-9]+) .*/\1/p' <<<"$final")
  ft=$(sed -nE 's/.* ft: ([0-9]+) .*/\1/p' <<<"$final")
  new=()
  for artifact in "$findings"/*; do
    [[ -f $artifact && $artifact != *.min ]] || continue
    [[ -f $artifact.min ]] && continue
    new+=("$artifact")
    # Minimize it (the shortest input that still fails the same way) beside the original.
    nice "$build/tests/fuzz/fuzz_$target" -minimize_crash=1 -max_total_time=60 -runs=100000 \
         -exact_artifact_path="$artifact.min" "$artifact" >"$artifact.minimize.log" 2>&1 || true
    [[ -f $artifact.min ]] || cp "$artifact" "$artifact.min"
  done
  line="$target: ${execs:-?} executions in ${seconds}s, cov ${cov:-?}, ft ${ft:-?}, corpus $(ls "$corpus" | wc -l), exit $status"
  if [[ ${#new[@]} -gt 0 || $status != 0 ]]; then
    found=1
    line+=", NEW FINDINGS: ${new[*]:-(see $log)}"
    grep -m3 -E 'ERROR: |runtime error|fuzz finding|terminate called' "$log" || true
  fi
  echo "$line"
  summary+=("$line")
done
echo
printf '%s\n' "${summary[@]}"
exit $found
