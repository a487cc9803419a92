#!/usr/bin/env bash
# The benchmarks on a machine with a real GPU, through the project's device tool.
#
# The device machine (NVIDIA H100/H200, its own OS image) has CMake and a compiler but none
# of Debian 12's libraries this project builds against, and no network. So the benchmark is
# built HERE and carried there with the one library it needs (Google Benchmark), plus the
# Vulkan loader as Debian packages (.gl/, as the device tool's README says); the SPIR-V is
# embedded in the binary.
#
#   1. here:   scripts/bench_device.sh prepare [BUILD_DIR]
#              builds vkspline_bench (default build/release), fills out/device-kit/ and .gl/
#              (both git-ignored), and prints the device tool call to make.
#   2. there:  VKS_GIT_COMMIT=<commit> bash scripts/bench_device.sh run
#              (the call printed by step 1: carry ["out/device-kit", ".gl"]). Unpacks the
#              loader if the machine has none, points it at the NVIDIA driver, runs the quick
#              plan (the adaptive subdivision and tessellation runs included) under a 220 s
#              limit and the bounded adaptive modes at 1e5 x 64 under 50 s more, and writes to
#              $OUT: bench.json (both runs), bench.txt, tables.md, device.txt and four charts
#              (the device tool brings back at most 8 files).
#   Local dry run of step 2 (on lavapipe: the anchor size, one run of each adaptive kind,
#   nothing unpacked):
#              OUT=/tmp/device-out VKS_DEVICE_DRY_RUN=1 bash scripts/bench_device.sh run
set -euo pipefail
cd "$(dirname "$0")/.."

kit=out/device-kit
mode=${1:-}

prepare() {
  local build_dir=${1:-build/release}
  if [[ ! -f "$build_dir/CMakeCache.txt" ]]; then
    cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  cmake --build "$build_dir" -j2 --target vkspline_bench
  rm -rf "$kit"
  mkdir -p "$kit/fallback"
  cp "$build_dir/bench/vkspline_bench" "$kit/"
  # Google Benchmark (Debian's soname) always; libstdc++ and libgcc only as a fallback for
  # an image older than Debian 12 (run uses them only if the binary would not load).
  cp -L "$(ldd "$kit/vkspline_bench" | awk '/libbenchmark/ {print $3}')" "$kit/"
  for lib in libstdc++.so.6 libgcc_s.so.1; do
    cp -L "$(ldd "$kit/vkspline_bench" | awk -v l="$lib" '$1 == l {print $3}')" "$kit/fallback/"
  done
  cp bench/plot.py "$kit/"
  # The adaptive benchmarks' track (the course data sits beside the checkout, which does not
  # travel): run points VKS_BENCH_TRACK at this copy.
  local track
  track=$("$kit/vkspline_bench" --list-plan | sed -n 's/^adaptive (long track \(.*\)), S x N:.*/\1/p')
  [[ -f "$track" ]] || { echo "no track file '$track': set VKS_BENCH_TRACK to goodRide.sp" >&2; exit 1; }
  cp "$track" "$kit/goodRide.sp"
  git rev-parse HEAD >"$kit/commit" 2>/dev/null || echo unknown >"$kit/commit"

  # The Vulkan loader, as the device README says (only libvulkan1: compute needs no EGL/GL).
  if ! ls .gl/libvulkan1_*.deb >/dev/null 2>&1; then
    mkdir -p .gl /tmp/amd64/partial
    local o=(-oAPT::Architecture=amd64 -oAPT::Architectures=amd64 -oDir::State::Lists=/tmp/amd64)
    apt-get "${o[@]}" update -qq
    (cd .gl && apt-get "${o[@]}" download libvulkan1)
  fi
  du -sh "$kit" .gl
  local commit
  commit=$(cat "$kit/commit")
  cat <<EOF

Kit ready. The device tool call (one call, under five minutes on the machine):
  run(command="VKS_GIT_COMMIT=$commit bash scripts/bench_device.sh run",
      carry=["$kit", ".gl"], timeout_s=420)
Then record \$OUT/tables.md beside the lavapipe figures in docs/BENCHMARKS.md.
EOF
}

run() {
  : "${OUT:?OUT must name the folder for the results (the device tool sets it)}"
  mkdir -p "$OUT"
  local dry=${VKS_DEVICE_DRY_RUN:-0}
  [[ -x "$kit/vkspline_bench" ]] || { echo "no $kit: run 'bench_device.sh prepare' first" >&2; exit 1; }

  if [[ "$dry" != 1 ]] && ! ldconfig -p | grep -q 'libvulkan\.so\.1'; then
    for f in .gl/*.deb; do dpkg -x "$f" /; done
    ldconfig
  fi
  local icd=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
  if [[ "$dry" != 1 && -z "${VK_DRIVER_FILES:-}" && -f "$icd" ]]; then
    export VK_DRIVER_FILES=$icd
  fi

  export LD_LIBRARY_PATH="$PWD/$kit${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
  if ldd "$kit/vkspline_bench" 2>&1 | grep -q 'not found'; then
    export LD_LIBRARY_PATH="$PWD/$kit/fallback:$LD_LIBRARY_PATH"
  fi
  export VKS_GIT_COMMIT=${VKS_GIT_COMMIT:-$(cat "$kit/commit")}
  export VKS_BENCH_TRACK="$PWD/$kit/goodRide.sp"

  {
    echo "date: $(date -u +%FT%TZ)"
    echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2-) ($(nproc) cores)"
    echo "kernel: $(uname -r)"
    command -v nvidia-smi >/dev/null && nvidia-smi --query-gpu=name,driver_version,memory.total \
      --format=csv,noheader
    echo "VK_DRIVER_FILES=${VK_DRIVER_FILES:-}"
  } >"$OUT/device.txt" 2>&1 || true
  cat "$OUT/device.txt"

  local filter=()
  # The dry run only proves the plumbing: the anchor size of the GPU and fast CPU paths, and
  # one adaptive pair, tessellation run and CPU subdivision on the carried track.
  [[ "$dry" == 1 ]] && filter=(--benchmark_filter='^((gpu_evaluate|gpu_write_only|cpu_fast|cpu_memset)/[a-z-]+/100000x128/(iter|min)|(gpu_adaptive_flatness|gpu_tessellation|cpu_subdivide_flatness)/catmull-rom/100000x1/good_ride/(max_length/)?iter)')
  # The limits (220 s + 50 s) keep the call inside five minutes even if the device is slower
  # than expected. vkspline_bench writes the JSON through a temporary file renamed into place
  # when every run has finished, so a run cut short by its limit leaves no bench.json (only
  # bench.txt, the console's copy), never a truncated one.
  set +e
  timeout 220 "$kit/vkspline_bench" --quick "${filter[@]}" \
    --benchmark_out="$OUT/bench.json" --benchmark_out_format=json 2>&1 | tee "$OUT/bench.txt"
  local status=${PIPESTATUS[0]}
  # The bounded adaptive modes at 6.4 M vertices (the full plan's 1e5 x 64): on a GPU the
  # quick plan's 1.6 M leave fixed costs visible; this is the size for the 10 G vertices/s
  # target. Merged into bench.json below.
  local large='^gpu_adaptive_(max_length|flatness|screen_flatness)/catmull-rom/100000x64/good_ride/iter'
  [[ "$dry" == 1 ]] && large='^gpu_adaptive_flatness/catmull-rom/100000x64/good_ride/iter'
  local scratch
  scratch=$(mktemp -d)
  timeout 50 "$kit/vkspline_bench" --benchmark_filter="$large" \
    --benchmark_out="$scratch/large.json" --benchmark_out_format=json 2>&1 | tee -a "$OUT/bench.txt"
  local large_status=${PIPESTATUS[0]}
  set -e
  echo "vkspline_bench exit status: $status (1e5 x 64 adaptive: $large_status)" | tee -a "$OUT/device.txt"

  # Tables and four charts, with whichever python3 has matplotlib there.
  local python=""
  for p in /usr/bin/python3 python3; do
    if "$p" -c 'import matplotlib' 2>/dev/null; then python=$p; break; fi
  done
  if [[ -n "$python" && -s "$OUT/bench.json" && -s "$scratch/large.json" ]]; then
    "$python" - "$OUT/bench.json" "$scratch/large.json" <<'PY' ||
import json, os, sys
with open(sys.argv[1]) as f:
    runs = json.load(f)
with open(sys.argv[2]) as f:
    runs["benchmarks"] += json.load(f)["benchmarks"]
# Written beside and renamed over, as every output: a failure leaves the first run's file.
temporary = os.path.join(os.path.dirname(sys.argv[1]), ".bench.json.merge")
with open(temporary, "w") as f:
    json.dump(runs, f, indent=1)
    f.flush()
    os.fsync(f.fileno())
os.replace(temporary, sys.argv[1])
PY
      echo "could not merge the 1e5 x 64 runs (a JSON cut short?)" | tee -a "$OUT/device.txt"
  fi
  if [[ -n "$python" && -s "$OUT/bench.json" ]]; then
    local plots
    plots=$(mktemp -d)
    "$python" "$kit/plot.py" "$OUT/bench.json" --out "$plots" --markdown "$OUT/tables.md" \
      >/dev/null || echo "plot.py failed (bench.json may be cut short)" | tee -a "$OUT/device.txt"
    for chart in throughput fraction_of_ceiling anchor adaptive; do
      [[ -f "$plots/$chart.png" ]] && cp "$plots/$chart.png" "$OUT/"
    done
  fi
  ls -l "$OUT"
  return "$status"
}

case "$mode" in
  prepare) shift; prepare "$@" ;;
  run) run ;;
  *) sed -n '2,22p' "$0"; exit 2 ;;
esac
