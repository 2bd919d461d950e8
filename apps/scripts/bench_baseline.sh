#!/usr/bin/env bash
# Builds this checkout's benchmarks (tests/bench/bench_*.cpp) against another commit's
# libraries, so docs/performance.md's "before -> now" ratios come from one harness and one
# run. Code a benchmark uses that the older commit lacks sits under #ifndef
# CAMNET_BENCH_BASELINE, which this defines.
# Usage: apps/scripts/bench_baseline.sh COMMIT DIR   (DIR: a new git worktree of COMMIT)
set -euo pipefail
COMMIT=${1:?commit to measure against}
DIR=${2:?directory for its worktree}
HERE=$(git rev-parse --show-toplevel)
git -C "$HERE" worktree add --detach "$DIR" "$COMMIT"
cp "$HERE"/tests/bench/bench_*.cpp "$DIR"/tests/bench/
cmake -S "$DIR" -B "$DIR/build/release" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS=-DCAMNET_BENCH_BASELINE
cmake --build "$DIR/build/release" -j2 --target bench_smoother bench_smoother_incremental \
  bench_detection bench_ekf_update
