#!/usr/bin/env bash
# The scale figures of docs/BENCHMARKS.md ("Scale"): a track of N control points (default 10
# million) in both formats, loaded (MB/s, peak RSS), sampled and tessellated on the CPU and
# the GPU backend; then `vkspline sample` streaming a growing number of rows, to /dev/null and
# to a file, with its peak RSS at each size.
#
#   scripts/scale.sh [--build-dir DIR] [--points N] [--rows "1e3 1e6 1e8"] [--file-rows "1e6 1e8"]
#                    [--parts "load sample tessellate stream"] [--no-gpu]
#
#   --build-dir  the CMake build folder with vkspline and bench/vkspline_track_load
#                (default build/release; built if missing)
#   --points     control points of the large track (default 10000000: 328 MB of .sp, 458 MB
#                of .json, written to a temporary folder and removed at the end)
#   --rows       sample sizes streamed to /dev/null, CSV (default "1e3 1e6 1e8")
#   --file-rows  sample sizes written to a file, --format bin (24 bytes a row; default
#                "1e3 1e6 1e8": 2.4 GB at 1e8, removed after each run)
#   --parts      which measurements (default all four)
#   --no-gpu     the CPU backend only
#
# Every command runs under /usr/bin/time in its own process: "peak RSS" is its maximum
# resident set. On a shared machine wall time follows the load; the CPU seconds (user +
# system) are the steadier figure, and the MB/s and rows/s given here are per CPU second.
# Run it under `nice -n 19` beside other work. Temporary files go to $TMPDIR (default /tmp).
set -euo pipefail
cd "$(dirname "$0")/.."

build_dir=build/release
points=10000000
rows_list="1e3 1e6 1e8"
file_rows_list="1e3 1e6 1e8"
parts="load sample tessellate stream"
backends="cpu gpu"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build_dir=$2; shift 2 ;;
    --points) points=$2; shift 2 ;;
    --rows) rows_list=$2; shift 2 ;;
    --file-rows) file_rows_list=$2; shift 2 ;;
    --parts) parts=$2; shift 2 ;;
    --no-gpu) backends="cpu"; shift ;;
    -h|--help) sed -n '2,24p' "$0"; exit 0 ;;
    *) echo "scale.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done

if [[ ! -x "$build_dir/vkspline" || ! -x "$build_dir/bench/vkspline_track_load" ]]; then
  [[ -f "$build_dir/CMakeCache.txt" ]] ||
    cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build_dir" -j2 --target vkspline vkspline_track_load
fi
cli=$build_dir/vkspline
work=$(mktemp -d "${TMPDIR:-/tmp}/vks-scale.XXXXXX")
trap 'rm -rf "$work"' EXIT
has() { [[ " $parts " == *" $1 "* ]]; }

# Runs a command under /usr/bin/time: prints "wall s, CPU s, peak RSS MB, exit status" and, when
# it failed, its last line of stderr. Sets $cpu_s for the caller.
measure() {
  local status=0
  /usr/bin/time -f '%e %U %S %M %x' -o "$work/time" "$@" >/dev/null 2>"$work/stderr" || status=$?
  read -r wall user sys rss_kb exit_status <"$work/time" || true
  # /usr/bin/time writes "Command exited with non-zero status N" first when it fails.
  if [[ ! $wall =~ ^[0-9.]+$ ]]; then read -r wall user sys rss_kb exit_status < <(tail -1 "$work/time"); fi
  cpu_s=$(awk -v u="$user" -v s="$sys" 'BEGIN { printf "%.2f", u + s }')
  printf '%8.1f s wall, %7.2f s CPU, peak RSS %7.1f MB, exit %s' "$wall" "$cpu_s" \
    "$(awk -v k="$rss_kb" 'BEGIN { print k * 1024 / 1e6 }')" "${exit_status:-$status}"
  if [[ $status -ne 0 ]]; then printf '\n      %s' "$(tail -1 "$work/stderr")"; fi
  printf '\n'
}

echo "scale.sh: $(date -u +%FT%TZ), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)," \
  "commit $(git rev-parse --short HEAD 2>/dev/null || echo unknown)"

if has load || has sample || has tessellate; then
  for format in sp json; do
    /usr/bin/python3 scripts/make_large_track.py "$points" "$format" "$work/large.$format"
  done
fi

if has load; then
  echo "## load ($points points; one process per file)"
  for format in sp json; do
    "$build_dir/bench/vkspline_track_load" "$work/large.$format" | sed "s|$work/||"
  done
fi

if has sample; then
  echo "## sample -n 1 -o /dev/null ($points points)"
  for format in sp json; do
    for backend in $backends; do
      printf '%-11s %-4s' "large.$format" "$backend"
      measure "$cli" sample "$work/large.$format" -n 1 --backend "$backend" -o /dev/null
    done
  done
fi

if has tessellate; then
  # Points 12.6 apart: --max-length 20 draws about one line a segment.
  echo "## tessellate --max-length 20 -o /dev/null ($points points)"
  for format in sp json; do
    for backend in $backends; do
      printf '%-11s %-4s' "large.$format" "$backend"
      measure "$cli" tessellate "$work/large.$format" --max-length 20 --backend "$backend" \
        -o /dev/null
    done
  done
fi

if has stream; then
  # 1001 points of the default basis (Catmull-Rom, open): 998 segments, rows = 998 N + 1.
  /usr/bin/python3 scripts/make_large_track.py 1001 sp "$work/small.sp"
  per_segment() { awk -v r="$1" 'BEGIN { n = int((r - 1) / 998 + 0.5); print (n < 1 ? 1 : n) }'; }
  rows_of() { awk -v n="$1" 'BEGIN { printf "%d", 998 * n + 1 }'; }
  echo "## sample streaming: 998 segments, rows = 998 N + 1"
  for backend in $backends; do
    for rows in $rows_list; do
      n=$(per_segment "$rows")
      printf '%-4s csv to /dev/null %12s rows' "$backend" "$(rows_of "$n")"
      measure "$cli" sample "$work/small.sp" -n "$n" --backend "$backend" -o /dev/null
      awk -v r="$(rows_of "$n")" -v c="$cpu_s" 'BEGIN { if (c > 0) printf "      %.3g rows per CPU second\n", r / c }'
    done
    for rows in $file_rows_list; do
      n=$(per_segment "$rows")
      printf '%-4s bin to a file  %12s rows' "$backend" "$(rows_of "$n")"
      measure "$cli" sample "$work/small.sp" -n "$n" --backend "$backend" --format bin \
        -o "$work/rows.bin"
      echo "      file: $(stat -c %s "$work/rows.bin" 2>/dev/null || echo none) bytes"
      rm -f "$work/rows.bin"
    done
  done
fi
