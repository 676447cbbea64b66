#!/usr/bin/env bash
# The whole test suite built with AddressSanitizer (leaks included) and
# UndefinedBehaviorSanitizer, in build-asan/ (issue 7). Any finding fails the test that
# triggered it (-fno-sanitize-recover: UBSan aborts instead of printing and going on).
#   scripts/sanitize.sh            configure, build, run ctest
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build build-asan -j"$(nproc)" --target mrfmesh mrfmesh_tests
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# install_downstream_find_package imports the installed Python module, which an uninstrumented
# /usr/bin/python3 cannot load when it is built with ASan; the plain build runs that test.
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 1500 -E '^install_downstream_find_package$'
echo "sanitize: passed in $(( $(date +%s) - start )) s"
