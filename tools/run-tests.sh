#!/usr/bin/env bash
# Every test stage of CI, in order (docs/reliability.md):
#   1. the Release build and its test suite (build/);
#   2. that build installed into a scratch prefix (build/install-check/prefix), and the two
#      example programs of problems/examples/ built against it and run (docs/examples.md);
#   3. the same suite built with AddressSanitizer and UndefinedBehaviorSanitizer (build-asan/);
#   4. the libFuzzer targets (clang, build-fuzz/), each run from its seed corpus for
#      DELASSUS_FUZZ_SECONDS seconds (60 unless set).
# Stops at the first failure. Each stage prints a header line and its wall time.
set -euo pipefail
cd "$(dirname "$0")/.."

fuzz_seconds=${DELASSUS_FUZZ_SECONDS:-60}
jobs=${DELASSUS_JOBS:-2}
release_dir=${DELASSUS_BUILD_DIR:-build}
asan_dir=${DELASSUS_ASAN_BUILD_DIR:-build-asan}
fuzz_dir=${DELASSUS_FUZZ_BUILD_DIR:-build-fuzz}

# Sanitizer settings for stages 3 and 4: stop at the first report; LeakSanitizer skips only the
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

stage "1/4 Release build and tests ($release_dir)"
cmake -S . -B "$release_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$release_dir" -j"$jobs"
ctest --test-dir "$release_dir" --output-on-failure -j"$jobs"
stage_done

stage "2/4 installed package and the examples built against it ($release_dir/install-check)"
# A scratch prefix inside the build folder, made afresh: the examples see only what
# `cmake --install` put there (find_package(Delassus) through CMAKE_PREFIX_PATH).
install_check=$release_dir/install-check
rm -rf "$install_check"
cmake --install "$release_dir" --prefix "$install_check/prefix" >/dev/null
prefix=$(cd "$install_check/prefix" && pwd)
for example in solve_fclib_file tresca_law; do
  cmake -S "problems/examples/$example" -B "$install_check/$example" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
  cmake --build "$install_check/$example" -j"$jobs"
done
example_problem=../shared/data/fclib/LMGC_100_PR_PerioBox-i00361-60-03000.hdf5
echo "--- run-tests: solve_fclib_file on $example_problem"
if [[ -f $example_problem ]]; then
  "$install_check/solve_fclib_file/solve_fclib_file" -problem "$example_problem" \
    -cs_type nsgs -cs_tol 1e-8 -cs_max_it 100000
else
  # As the tests that read ../shared/data: a fresh clone has none.
  echo "SKIPPED: $example_problem is absent (no ../shared/data beside this clone)"
fi
echo "--- run-tests: tresca_law"
"$install_check/tresca_law/tresca_law"
stage_done

stage "3/4 ASan+UBSan build and tests ($asan_dir)"
cmake -S . -B "$asan_dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDELASSUS_SANITIZE=ON
cmake --build "$asan_dir" -j"$jobs" --target delassus_tests delassus
PETSC_OPTIONS="${PETSC_OPTIONS:-} -no_signal_handler" \
  ctest --test-dir "$asan_dir" --output-on-failure -j"$jobs"
stage_done

stage "4/4 libFuzzer targets, ${fuzz_seconds} s each ($fuzz_dir)"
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
  # of our code are checked by stage 3. -malloc_limit_mb above -rss_limit_mb: libhdf5 asks for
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
