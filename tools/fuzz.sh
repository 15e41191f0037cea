#!/usr/bin/env bash
# Builds the libFuzzer targets (the `fuzz` preset: clang, ASan + UBSan) in
# build-fuzz and runs them all for SECONDS (default 60) over their committed seed
# corpus fuzz/corpus/<target>/. New inputs go to build-fuzz/corpus/<target>/
# (kept between runs, so longer runs build on shorter ones); a finding is
# written to build-fuzz/findings/<target>/ and fails the script.
#
#   tools/fuzz.sh                  # every target for 60 s, side by side (what CI runs)
#   tools/fuzz.sh 3600             # every target for an hour
#   tools/fuzz.sh 600 obj scene    # only these targets
#   # one target on both cores, unbounded:
#   build-fuzz/bin/fuzz_geometry -jobs=2 -workers=2 build-fuzz/corpus/geometry fuzz/corpus/geometry
#
# Reproduce a finding: build-fuzz/bin/fuzz_<target> build-fuzz/findings/<target>/crash-...
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene obj geometry jobs ply stl gltf obj_mtl)

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz

# The targets run at the same time (CI's bound is then SECONDS in all, not
# per target); each gets its own log.
pids=()
for target in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$target" "build-fuzz/findings/$target"
  dict=()
  [ -f "fuzz/$target.dict" ] && dict=(-dict="fuzz/$target.dict")
  # -timeout: a single input running 10 s is a hang; -rss_limit_mb: an input
  # that needs more than 2 GiB is a finding (loader limits should refuse it).
  "build-fuzz/bin/fuzz_$target" "build-fuzz/corpus/$target" "fuzz/corpus/$target" "${dict[@]}" \
    -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="build-fuzz/findings/$target/" -print_final_stats=1 \
    >"build-fuzz/findings/$target/last-run.log" 2>&1 &
  pids+=($!)
done
status=0
for k in "${!targets[@]}"; do
  target=${targets[$k]}
  log="build-fuzz/findings/$target/last-run.log"
  if wait "${pids[$k]}"; then
    echo "fuzz_$target: $(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -1)"
  else
    echo "fuzz_$target: FINDING (log: $log)"
    tail -40 "$log"
    status=1
  fi
done
exit $status
