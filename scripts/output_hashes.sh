#!/usr/bin/env bash
# Hashes every output a refactoring must keep byte-identical: the CLI (sample on both backends
# in CSV, binary and SVG, tessellate in every mode on every backend, check, the messages and
# exit statuses of refused inputs) for every bundled and course track, read with its own
# settings and as every basis, open and closed; and the coaster's headless frames.
#
#   scripts/output_hashes.sh [BUILD_DIR] > before.txt     # default build/release
#   ... refactor, rebuild ...
#   scripts/output_hashes.sh [BUILD_DIR] > after.txt && diff before.txt after.txt
#
# One line per output: its SHA-256, then what produced it. The course tracks are read from
# ../shared/tracks-usc beside the checkout (or $VKSPLINE_USC_TRACKS) when present. It takes a
# few minutes on lavapipe; VKSPLINE_HASH_QUICK=1 leaves out the coaster and the closed readings,
# VKSPLINE_HASH_PARTS="coaster" (or "cli") hashes only that part.
set -uo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
cli=$build/vkspline
coaster=$build/vkspline_coaster
usc=${VKSPLINE_USC_TRACKS:-../shared/tracks-usc}
[[ -x $cli ]] || { echo "output_hashes: no CLI at $cli (build first)" >&2; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Queues a command: NAME then the command. run_queue runs them all, $VKSPLINE_HASH_JOBS at a
# time (default: the core count), each in its own folder; its standard output and standard
# error (the folders' and binaries' paths replaced in both), exit status and every file it
# wrote under OUT (its folder's out/, passed as the literal word OUT) are hashed together, one
# line per command, in order.
jobs=0
record() {
  local name=$1
  shift
  printf '%s\n' "$name" >"$work/job$jobs.name"
  printf '%q ' "$@" >"$work/job$jobs.cmd"
  jobs=$((jobs + 1))
}
run_one() {
  local job=$1 dir=$work/run$1
  mkdir -p "$dir/out"
  local command clean
  command=$(sed "s|OUT|$dir/out|g" "$work/job$job.cmd")
  # The folders and the binaries' paths (help text names argv[0]) are the run's, not the output's.
  clean="s|$dir|WORK|g; s|$work|WORK|g; s|$coaster|COASTER|g; s|$cli|VKSPLINE|g"
  eval "$command" >"$dir/stdout" 2>"$dir/stderr"
  local status=$?
  {
    echo "status $status"
    sed "$clean" "$dir/stdout"
    echo "--- stderr"
    sed "$clean" "$dir/stderr"
    (cd "$dir/out" && find . -type f | sort | while read -r f; do echo "--- $f"; cat "$f"; done)
  } | sha256sum | cut -c1-64 >"$work/job$job.hash"
  rm -rf "$dir"
}
run_queue() {
  export -f run_one
  export work cli coaster
  seq 0 $((jobs - 1)) | xargs -P "${VKSPLINE_HASH_JOBS:-$(nproc)}" -I{} bash -c 'run_one {}'
  for ((j = 0; j < jobs; j++)); do
    echo "$(cat "$work/job$j.hash")  $(cat "$work/job$j.name")"
  done
}

tracks=(tracks/*.json)
if [[ -d $usc/splines ]]; then
  tracks+=("$usc"/splines/*.sp "$usc/track.txt")
else
  echo "output_hashes: no course tracks at $usc" >&2
fi

# The scale of a track: the largest extent of its default samples (1 when it cannot be read).
extent_of() {
  "$cli" sample "$1" -n 4 2>/dev/null | awk -F, 'NR > 1 {
      for (i = 4; i <= 6; i++) { if (!(i in lo) || $i < lo[i]) lo[i] = $i; if (!(i in hi) || $i > hi[i]) hi[i] = $i } }
    END { e = 0; for (i = 4; i <= 6; i++) if (hi[i] - lo[i] > e) e = hi[i] - lo[i]; print (e > 0 ? e : 1) }'
}

readings=("")
for basis in catmull-rom bspline natural bezier hermite; do
  readings+=("--basis $basis" "--basis $basis --open")
  [[ ${VKSPLINE_HASH_QUICK:-0} == 1 ]] || readings+=("--basis $basis --closed")
done
readings+=("--open" "--tension 0.3")
[[ ${VKSPLINE_HASH_QUICK:-0} == 1 ]] || readings+=("--closed")

parts=${VKSPLINE_HASH_PARTS:-cli coaster}
[[ " $parts " == *" cli "* ]] || tracks=()
for track in "${tracks[@]}"; do
  name=${track#"$usc"/}
  e=$(extent_of "$track")
  length=$(awk -v e="$e" 'BEGIN { printf "%.6g", e / 150 }')
  tolerance=$(awk -v e="$e" 'BEGIN { printf "%.6g", e / 3000 }')
  recursion=$(awk -v e="$e" 'BEGIN { printf "%.6g", e / 60 }')
  for reading in "${readings[@]}"; do
    # shellcheck disable=SC2086
    set -- $reading
    label="$name [$reading]"
    record "check --joints $label" "$cli" check "$track" "$@" --joints
    record "sample cpu csv $label" "$cli" sample "$track" "$@" -n 7
    record "sample cpu bin+svg $label" "$cli" sample "$track" "$@" -n 5 --format bin \
      --out OUT/s.bin --svg OUT/s.svg
    record "sample gpu csv $label" "$cli" sample "$track" "$@" -n 7 --backend gpu
    record "sample gpu bin $label" "$cli" sample "$track" "$@" -n 33 --format bin --backend gpu \
      --out OUT/g.bin
    for backend in cpu gpu tess; do
      record "tessellate $backend max-length $length $label" \
        "$cli" tessellate "$track" "$@" --max-length "$length" --backend $backend
      record "tessellate $backend tolerance $tolerance $label" \
        "$cli" tessellate "$track" "$@" --tolerance "$tolerance" --backend $backend
      # The tessellator has no recursive mode: its refusal is hashed once, below.
      [[ $backend == tess ]] || record "tessellate $backend recursive $recursion $label" \
        "$cli" tessellate "$track" "$@" --recursive "$recursion" --max-depth 12 --backend $backend
    done
  done
done

# Refused inputs: the message and the status.
if [[ " $parts " == *" cli "* ]]; then
printf '3\n0 0 0\n1 0 0\n' >"$work/short.sp"
printf '4\n0 0 0\n1 0 0\n2 x 0\n3 0 0\n' >"$work/token.sp"
printf '{"format": "vkspline-track", "version": 1, "curves": [{"points": [[0,0,0]], "tensoin": 1}]}' \
  >"$work/typo.json"
for bad in short.sp token.sp typo.json missing.sp; do
  record "refused sample $bad" "$cli" sample "$work/$bad" -n 4
  record "refused tessellate gpu $bad" "$cli" tessellate "$work/$bad" --max-length 0.1 --backend gpu
done
record "refused per-segment 0" "$cli" sample tracks/showcase.json -n 0
record "refused tolerance -1" "$cli" tessellate tracks/showcase.json --tolerance -1
record "refused backend" "$cli" sample tracks/showcase.json --backend nope
record "refused tess recursive" "$cli" tessellate tracks/showcase.json --recursive 1 --backend tess
record "refused too many vertices" "$cli" tessellate tracks/showcase.json --max-length 1e-7 --backend gpu
record "help" "$cli" --help
for command in sample tessellate check info; do record "help $command" "$cli" $command --help; done
fi

if [[ -x $coaster && ${VKSPLINE_HASH_QUICK:-0} != 1 && " $parts " == *" coaster "* ]]; then
  frames() { record "coaster $*" "$coaster" --headless --width 320 --height 180 --record OUT "$@"; }
  frames --frames 4
  frames --frames 3 --camera orbit
  frames --frames 3 --orientation rmf --start 200
  frames --frames 3 --orientation sloan --speed constant
  frames --frames 2 --no-supports --tolerance 0.05
  for track in tracks/*.json; do frames "$track" --frames 2 --start 30; done
  if [[ -d $usc/splines ]]; then
    for track in "$usc"/splines/*.sp; do frames "$track" --frames 2 --start 10; done
    frames "$usc/track.txt" --frames 2 --curve 1
    frames "$usc/splines/goodRide.sp" --frames 2 --basis bspline --closed
  fi
  record "coaster help" "$coaster" --help
fi

run_queue
