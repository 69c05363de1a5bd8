#!/usr/bin/env bash
# Every test stage of CI, in order (docs/reliability.md):
#   1. the Release build and its test suite (build/);
#   2. the same suite built with AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/);
#   3. the libFuzzer targets (clang, build-fuzz/), each run from its seed corpus for
#      DELASSUS_FUZZ_SECONDS seconds (60 unless set).
# Stops at the first failure. Each stage prints a header line and its wall time.
set -euo pipefail
cd "$(dirname "$0")/.."

fuzz_seconds=${DELASSUS_FUZZ_SECONDS:-60}
jobs=${DELASSUS_JOBS:-2}
release_dir=${DELASSUS_BUILD_DIR:-build}
asan_dir=${DELASSUS_ASAN_BUILD_DIR:-build-asan}
fuzz_dir=${DELASSUS_FUZZ_BUILD_DIR:-build-fuzz}

# Sanitizer settings for stages 2 and 3: stop at the first report; LeakSanitizer skips only the
# third-party frames of tools/lsan.supp (Open MPI's finalize; what PetscInitialize allocates is
# not tracked at all, problems/cli/startup_leak_scope.hpp); PETSc's own signal handler is off so
# that a crash reaches AddressSanitizer with its stack.
export ASAN_OPTIONS=${ASAN_OPTIONS:-fast_unwind_on_malloc=0:allocator_may_return_null=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tools/lsan.supp:print_suppressions=0}

script_start=$SECONDS
stage_start=0
stage() {
  stage_start=$SECONDS
  echo
  echo "=== run-tests: $* ==="
}
stage_done() {
  echo "=== run-tests: done in $((SECONDS - stage_start)) s ==="
}

stage "1/3 Release build and tests ($release_dir)"
cmake -S . -B "$release_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$release_dir" -j"$jobs"
ctest --test-dir "$release_dir" --output-on-failure -j"$jobs"
stage_done

stage "2/3 ASan+UBSan build and tests ($asan_dir)"
cmake -S . -B "$asan_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDELASSUS_SANITIZE=ON
cmake --build "$asan_dir" -j"$jobs" --target delassus_tests delassus
PETSC_OPTIONS="${PETSC_OPTIONS:-} -no_signal_handler" \
  ctest --test-dir "$asan_dir" --output-on-failure -j"$jobs"
stage_done

stage "3/3 libFuzzer targets, ${fuzz_seconds} s each ($fuzz_dir)"
cmake -S . -B "$fuzz_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDELASSUS_FUZZ=ON -DBUILD_TESTING=OFF \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++
cmake --build "$fuzz_dir" -j"$jobs" --target fclib_fuzzer lcp_fuzzer options_fuzzer
source_dir=$PWD
fuzz_abs=$(cd "$fuzz_dir" && pwd)
for name in fclib lcp options; do
  # New inputs go to the build folder's corpus; the committed seeds are only read.
  mkdir -p "$fuzz_dir/fuzz/corpus/$name" "$fuzz_dir/fuzz/artifacts/$name"
  echo "--- run-tests: ${name}_fuzzer for ${fuzz_seconds} s"
  # -close_fd_mask=1: PETSc's -help and -cs_view print to stdout; libFuzzer reports on stderr.
  # detect_leaks=0 (libFuzzer's and ASan's at exit): HDF5 and PETSc leak on their own error
  # paths (a malformed object header, an unknown -cs_nsgs_ordering value, a broken YAML
  # string; docs/reliability.md), which would stop every run in its first seconds; the leaks
  # of our code are checked by stage 2. -malloc_limit_mb above -rss_limit_mb: libhdf5 asks for
  # the size a corrupt local heap claims (3 GB in the seed local-heap-of-3-gb.hdf5) and never
  # touches it before the read fails; memory in use is still bounded by -rss_limit_mb. A crash,
  # undefined behaviour, a hang (-timeout) or a resident size above 2 GB fails the stage.
  # Run from a scratch folder: PETSc writes what a fuzzed viewer option names (a bare
  # "binary" viewer makes ./binaryoutput) into the working directory, which must not be the
  # source tree.
  mkdir -p "$fuzz_dir/fuzz/work/$name"
  (cd "$fuzz_dir/fuzz/work/$name" &&
    ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" \
      "$fuzz_abs/fuzz/${name}_fuzzer" -max_total_time="$fuzz_seconds" -timeout=25 \
      -rss_limit_mb=2048 -malloc_limit_mb=65536 -detect_leaks=0 -close_fd_mask=1 -print_final_stats=1 \
      -artifact_prefix="$fuzz_abs/fuzz/artifacts/$name/" \
      "$fuzz_abs/fuzz/corpus/$name" "$source_dir/tests/fuzz/corpus/$name")
done
stage_done

echo
echo "=== run-tests: every stage passed in $((SECONDS - script_start)) s ==="
