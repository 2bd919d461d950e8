#!/usr/bin/env bash
# Runs every libFuzzer target (tests/fuzz, docs/reliability.md) one after the other, each for
# FUZZ_SECONDS, and prints executions / crashes / hangs / leaks / out-of-memory per target.
#   apps/scripts/fuzz.sh BUILD_DIR [TARGET...]     (make fuzz does this for build/asan)
# Environment: FUZZ_SECONDS (default 600), FUZZ_TIMEOUT (seconds one input may take, default 25),
# FUZZ_RSS_MB (default 2048), FUZZ_RUNS (stop a target after this many executions; default none).
# Each target's corpus grows in BUILD_DIR/fuzz/corpus/<name> (seeded from tests/fuzz/corpus);
# inputs that fail are saved in BUILD_DIR/fuzz/artifacts/<name>/. Exit 1 if any target failed.
set -uo pipefail
build=${1:?usage: fuzz.sh BUILD_DIR [TARGET...]}
shift
src=$(cd "$(dirname "$0")/../.." && pwd)
seconds=${FUZZ_SECONDS:-600}
timeout=${FUZZ_TIMEOUT:-25}
rss=${FUZZ_RSS_MB:-2048}
runs=${FUZZ_RUNS:-}
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$src"/tests/fuzz/fuzz_*.cpp; do
    n=$(basename "$f" .cpp)
    [ "$n" = fuzz_support ] || targets+=("${n#fuzz_}")
  done
fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
summary=()
failed=0
printf '%s: %s s per target, -timeout=%s, -rss_limit_mb=%s%s\n' "$(date -u '+%Y-%m-%d %H:%M UTC')" \
  "$seconds" "$timeout" "$rss" "${runs:+, at most $runs executions}"
for name in "${targets[@]}"; do
  bin="$build/fuzz/fuzz_$name"
  if [ ! -x "$bin" ]; then
    echo "fuzz: $bin is not built (cmake --build $build --target fuzz_targets)" >&2
    exit 1
  fi
  corpus="$build/fuzz/corpus/$name"
  artifacts="$build/fuzz/artifacts/$name"
  mkdir -p "$corpus" "$artifacts"
  log="$build/fuzz/$name.log"
  start=$(date +%s)
  "$bin" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb="$rss" \
    -detect_leaks=1 -print_final_stats=1 -artifact_prefix="$artifacts/" ${runs:+-runs=$runs} \
    "$corpus" "$src/tests/fuzz/corpus/$name" >"$log" 2>&1
  rc=$?
  elapsed=$(($(date +%s) - start))
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  crashes=$(find "$artifacts" -name 'crash-*' | wc -l)
  hangs=$(find "$artifacts" -name 'timeout-*' | wc -l)
  leaks=$(find "$artifacts" -name 'leak-*' | wc -l)
  ooms=$(find "$artifacts" -name 'oom-*' | wc -l)
  [ -n "$execs" ] || execs="?"
  line=$(printf '%-20s %6s s %11s execs %3s crashes %3s hangs %3s leaks %3s ooms  exit %s' \
    "$name" "$elapsed" "$execs" "$crashes" "$hangs" "$leaks" "$ooms" "$rc")
  echo "$line"
  summary+=("$line")
  if [ "$rc" -ne 0 ] || [ $((crashes + hangs + leaks + ooms)) -ne 0 ]; then
    failed=1
    echo "  see $log and $artifacts/" >&2
  fi
done
exit $failed
