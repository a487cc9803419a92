#!/usr/bin/env bash
# The installed package as a consumer uses it:
#   package_test.sh TEST SOURCE_DIR BUILD_DIR WORK VKSPLINE ROWS_CHECK PYTHON
# WORK (under the build folder) keeps the prefix, the consumers' builds and the render's PNG
# (WORK/render_curve.png) between the cases and after them.
set -uo pipefail
test_name=$1 source_dir=$2 build_dir=$3 work=$4 vkspline=$5 rows_check=$6 python=$7
fail() { echo "FAIL: $*" >&2; exit 1; }
prefix=$work/prefix
track=$source_dir/tracks/showcase.json
# The consumers build like a user's project: their own flags, no C++ standard of their own
# (GCC 12 defaults to C++17; the targets must bring C++20), warnings as errors.
consumer_flags="-Wall -Wextra -Wno-missing-field-initializers -Werror"

# A GPU case without a device: skipped (77), except under CI=true.
no_device() {
  [[ "${CI:-}" == true ]] && fail "no Vulkan device under CI=true: $*"
  echo "no Vulkan device: skipped"; exit 77
}

case $test_name in
  installs_and_find_package_builds_the_examples)
    rm -rf "$work" && mkdir -p "$work"
    cmake --install "$build_dir" --prefix "$prefix" >"$work/install.log" 2>&1 ||
      fail "cmake --install: $(tail -5 "$work/install.log")"
    for file in include/vkspline/vkspline.hpp include/vkspline/version.hpp include/vkspline/core/spline.hpp \
                include/vkspline/gpu/subdivider.hpp include/vkspline/shaders/spline_layout.h \
                lib/cmake/vkspline/vksplineConfig.cmake lib/cmake/vkspline/vksplineConfigVersion.cmake \
                lib/cmake/vkspline/vksplineTargets.cmake bin/vkspline; do
      [[ -f "$prefix/$file" ]] || fail "the install lacks $file"
    done
    # Internal headers and the embedded SPIR-V stay out.
    leaked=$(find "$prefix/include" -path '*detail*' -o -name '*_comp.h' -o -path '*subdivision/*' | head -3)
    [[ -z "$leaked" ]] || fail "internal files installed: $leaked"
    grep -rq '#include "gpu/\|#include "core/' "$prefix/include" && fail "an installed header includes an internal one"
    cmake -S "$source_dir/examples" -B "$work/examples" -G Ninja -DCMAKE_BUILD_TYPE=Release \
          -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_CXX_FLAGS="$consumer_flags" >"$work/configure.log" 2>&1 ||
      fail "configuring the examples against the prefix: $(tail -20 "$work/configure.log")"
    cmake --build "$work/examples" >"$work/build.log" 2>&1 || fail "building the examples: $(grep -m5 -A5 error "$work/build.log")"
    for example in core_only sample_curve render_curve; do
      [[ -x "$work/examples/$example" ]] || fail "no $example built"
    done
    # core_only does not link the Vulkan loader, nor does sample_curve (loaded at run time).
    for example in core_only sample_curve; do
      readelf -d "$work/examples/$example" | grep -q 'NEEDED.*libvulkan' && fail "$example links libvulkan"
    done
    echo "installed into $prefix; examples built in $work/examples"
    ;;
  examples_print_the_reference_rows)
    for t in "$track" "$source_dir/tracks/natural_closed.json" "$source_dir/tracks/bezier_s.json"; do
      "$vkspline" sample "$t" --backend cpu -n 8 >"$work/cpu.csv" 2>/dev/null || fail "vkspline sample $t"
      # core_only: the CPU reference, byte for byte the CLI's rows.
      "$work/examples/core_only" "$t" 8 "$work/written.json" >"$work/core.csv" 2>"$work/core.err" ||
        fail "core_only $t: $(cat "$work/core.err")"
      cmp -s "$work/cpu.csv" "$work/core.csv" || fail "core_only's rows of $t differ from vkspline sample --backend cpu"
      "$vkspline" sample "$work/written.json" --backend cpu -n 8 >"$work/again.csv" 2>/dev/null ||
        fail "core_only's JSON of $t does not load"
      cmp -s "$work/cpu.csv" "$work/again.csv" || fail "core_only's JSON of $t samples differently"
      # sample_curve: the GPU rows, within the derived float32 bound of the CPU's.
      "$work/examples/sample_curve" "$t" 8 >"$work/gpu.csv" 2>"$work/gpu.err"
      rc=$?
      if ((rc == 1)) && grep -q 'mesa-vulkan-drivers' "$work/gpu.err"; then no_device "$(cat "$work/gpu.err")"; fi
      ((rc == 0)) || fail "sample_curve $t: exit $rc: $(cat "$work/gpu.err")"
      cut -d, -f1-3 "$work/cpu.csv" >"$work/ck"; cut -d, -f1-3 "$work/gpu.csv" >"$work/gk"
      cmp -s "$work/ck" "$work/gk" || fail "sample_curve's rows of $t are not the CPU's rows"
      "$rows_check" samples "$work/cpu.csv" "$work/gpu.csv" "$t" -n 8 >"$work/check" 2>&1 ||
        fail "sample_curve's values of $t: $(cat "$work/check")"
      echo "$(basename "$t"): $(tail -1 "$work/check")"
    done
    # Without the loader, core_only still runs; sample_curve names what to install.
    env VKSPLINE_VULKAN_LIBRARY="$work/none/libvulkan.so.1" "$work/examples/core_only" "$track" 8 >/dev/null 2>&1 ||
      fail "core_only without the loader"
    env VKSPLINE_VULKAN_LIBRARY="$work/none/libvulkan.so.1" "$work/examples/sample_curve" "$track" 8 \
      >/dev/null 2>"$work/gpu.err" && fail "sample_curve ran without the loader"
    grep -q 'libvulkan1 mesa-vulkan-drivers' "$work/gpu.err" || fail "sample_curve without the loader: $(cat "$work/gpu.err")"
    ;;
  render_example_draws_the_curve_where_the_reference_says)
    VKSPLINE_EXAMPLE_VALIDATION=1 "$work/examples/render_curve" "$track" "$work/render_curve.png" \
      >"$work/render.out" 2>&1
    rc=$?
    if ((rc == 1)) && grep -q 'no Vulkan device\|mesa-vulkan-drivers' "$work/render.out"; then no_device "$(cat "$work/render.out")"; fi
    ((rc == 0)) || fail "render_curve: exit $rc (3: validation messages): $(tail -20 "$work/render.out")"
    cat "$work/render.out"
    [[ -s "$work/render_curve.png" ]] || fail "no PNG written"
    "$vkspline" sample "$track" --backend cpu -n 64 >"$work/reference.csv" 2>/dev/null || fail "vkspline sample"
    "$python" "$source_dir/tests/package/check_render.py" "$work/render_curve.png" "$work/reference.csv" ||
      fail "the rendered curve is not where the reference says"
    echo "picture: $work/render_curve.png"
    ;;
  version_file_accepts_this_minor_and_refuses_a_newer_major)
    version=$(sed -n 's/^#define VKSPLINE_VERSION_STRING "\(.*\)"/\1/p' "$prefix/include/vkspline/version.hpp")
    major=${version%%.*} rest=${version#*.} minor=${rest%%.*}
    [[ -n "$major" && -n "$minor" ]] || fail "no version in the installed version.hpp"
    for request in "$major.$minor" "$major"; do
      cmake -S "$source_dir/tests/package/version_check" -B "$work/version_$request" \
            -DCMAKE_PREFIX_PATH="$prefix" -DVKSPLINE_REQUEST="$request" >"$work/v.log" 2>&1 ||
        fail "find_package(vkspline $request) refused version $version: $(tail -5 "$work/v.log")"
    done
    for request in "$((major + 1)).0" "$major.$((minor + 1))"; do
      cmake -S "$source_dir/tests/package/version_check" -B "$work/version_$request" \
            -DCMAKE_PREFIX_PATH="$prefix" -DVKSPLINE_REQUEST="$request" >"$work/v.log" 2>&1 &&
        fail "find_package(vkspline $request) accepted version $version"
      grep -q "compatible with requested version \"$request\"" "$work/v.log" ||
        fail "refusal of $request says: $(tail -5 "$work/v.log")"
    done
    echo "version $version: accepts $major.$minor and $major, refuses $((major + 1)).0 and $major.$((minor + 1))"
    ;;
  add_subdirectory_builds_the_examples_and_nothing_else)
    dir=$work/subdirectory
    rm -rf "$dir"
    cmake -S "$source_dir/tests/package/subdirectory" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
          -DVKSPLINE_SOURCE_DIR="$source_dir" -DCMAKE_CXX_FLAGS="$consumer_flags" >"$dir.log" 2>&1 ||
      fail "configuring the add_subdirectory consumer: $(tail -20 "$dir.log")"
    # Only the libraries and the consumer's own targets: no tests, benchmarks, tools or demo.
    targets=$(ninja -C "$dir" -t targets all 2>/dev/null | cut -d: -f1)
    grep -qx 'vkspline_gpu\|.*libvkspline_gpu.a' <<<"$targets" || fail "no vkspline_gpu in the subproject build"
    for unwanted in gpu_tests core_tests coaster_tests fuzz_replay_sp vkspline_bench vkspline vkspline_coaster; do
      grep -qx "$unwanted" <<<"$targets" && fail "a subproject build has the target $unwanted"
    done
    grep -q 'add_test\|gtest' "$dir/vkspline/CTestTestfile.cmake" 2>/dev/null && fail "a subproject build adds vkspline's tests"
    cmake --build "$dir" --target core_only sample_curve render_curve >"$dir.build.log" 2>&1 ||
      fail "building the examples with add_subdirectory: $(grep -m5 -A5 error "$dir.build.log")"
    "$dir/examples/core_only" "$track" 8 >"$work/sub.csv" 2>/dev/null || fail "core_only (add_subdirectory)"
    "$vkspline" sample "$track" --backend cpu -n 8 >"$work/cpu.csv" 2>/dev/null
    cmp -s "$work/cpu.csv" "$work/sub.csv" || fail "core_only (add_subdirectory) rows differ"
    echo "add_subdirectory: the examples built and ran; no vkspline tests, tools or benchmarks"
    ;;
  deb_packages_hold_the_headers_libraries_tools_and_config)
    command -v dpkg-deb >/dev/null || fail "dpkg-deb missing"
    rm -rf "$work/deb" && mkdir -p "$work/deb"
    (cd "$build_dir" && cpack -G DEB -B "$work/deb") >"$work/cpack.log" 2>&1 || fail "cpack: $(tail -20 "$work/cpack.log")"
    dev=$(ls "$work"/deb/libvkspline-dev_*.deb 2>/dev/null | head -1)
    tools=$(ls "$work"/deb/vkspline-tools_*.deb 2>/dev/null | head -1)
    [[ -n "$dev" && -n "$tools" ]] || fail "cpack made: $(ls "$work/deb")"
    dpkg-deb -c "$dev" >"$work/dev.list"; dpkg-deb -c "$tools" >"$work/tools.list"
    echo "== $(basename "$dev")"; awk '{print $6}' "$work/dev.list" | grep -v '/$'
    echo "== $(basename "$tools")"; awk '{print $6}' "$work/tools.list" | grep -v '/$'
    for file in usr/include/vkspline/vkspline.hpp usr/include/vkspline/version.hpp usr/include/vkspline/gpu/context.hpp \
                usr/lib/libvkspline_core.a usr/lib/libvkspline_gpu.a usr/lib/cmake/vkspline/vksplineConfig.cmake \
                usr/lib/cmake/vkspline/vksplineConfigVersion.cmake usr/lib/cmake/vkspline/vksplineTargets.cmake; do
      grep -q "\./$file\$" "$work/dev.list" || fail "$(basename "$dev") lacks $file"
    done
    for file in usr/bin/vkspline usr/bin/vkspline_coaster; do
      grep -q "\./$file\$" "$work/tools.list" || fail "$(basename "$tools") lacks $file"
    done
    grep -q 'usr/bin' "$work/dev.list" && fail "the -dev package holds tools"
    dpkg-deb -f "$dev" Depends | grep -q 'libglm-dev' || fail "libvkspline-dev does not depend on libglm-dev"
    # Installing the package makes find_package work: its files extracted as a root, the
    # examples configure and build against root/usr.
    root=$work/deb/root
    dpkg-deb -x "$dev" "$root" || fail "dpkg-deb -x"
    cmake -S "$source_dir/examples" -B "$work/deb/examples" -G Ninja -DCMAKE_PREFIX_PATH="$root/usr" \
          -DCMAKE_CXX_FLAGS="$consumer_flags" >"$work/deb.configure.log" 2>&1 ||
      fail "find_package against the .deb's files: $(tail -10 "$work/deb.configure.log")"
    cmake --build "$work/deb/examples" --target core_only >"$work/deb.build.log" 2>&1 ||
      fail "building against the .deb's files: $(grep -m5 -A5 error "$work/deb.build.log")"
    ;;
  *) fail "unknown test $test_name" ;;
esac
echo "PASS: $test_name"
