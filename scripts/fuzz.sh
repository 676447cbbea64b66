#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ (one per reader: OBJ, OFF, PLY, STL; the PLY and
# STL harnesses cover the ASCII and the binary encodings; plystream the PLY read by offsets) with clang 14 and
# -fsanitize=fuzzer,address,undefined, then runs each for SECONDS seconds (default 600),
# JOBS at a time (default: the number of cores).
#
#   scripts/fuzz.sh [SECONDS] [JOBS] [FORMAT...]     e.g. scripts/fuzz.sh 60 2 ply stl
#
# Work is in build-fuzz/: binaries, corpus/<format> (seeded from tests/data/io and
# tests/data/robust, kept between runs), logs/<format>.log, and crash-*/leak-*/timeout-*
# files under findings/<format>/. A finding goes into tests/data/robust/fuzz/ (with the
# format's extension) once fixed: test_robustness.cpp reads every file there.
# Exit status: 0 when no fuzzer found anything, 1 otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
jobs=${2:-$(nproc)}
shift $(( $# > 2 ? 2 : $# ))
formats=("$@")
((${#formats[@]})) || formats=(obj off ply plystream stl)

# clang 14 with the fuzzer and sanitizer runtimes (Debian 12: clang-14, libclang-rt-14-dev).
if ! command -v clang++-14 >/dev/null || ! dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q "install ok installed"; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends clang-14 libclang-rt-14-dev
fi

out=build-fuzz
mkdir -p "$out/obj" "$out/logs"
flags=(-std=c++20 -g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined
       -fno-sanitize-recover=undefined -Isrc -Iinclude -I/usr/include/eigen3)
io_sources=(polygon_soup attributes read_obj read_off read_ply ply_stream read_stl validate)
# The io sources once, as objects for every harness (-fsanitize=fuzzer-no-link: no main).
objs=()
builds=()  # the compilers run in the background; a failed one stops the script (wait alone returns 0)
wait_builds() {
  for pid in "${builds[@]}"; do wait "$pid" || { echo "fuzz.sh: a build failed (above)" >&2; exit 1; }; done
  builds=()
}
for s in "${io_sources[@]}"; do
  o="$out/obj/$s.o"
  if [ ! -f "$o" ] || [ "src/io/$s.cpp" -nt "$o" ] || [ src/io/io_common.h -nt "$o" ] || [ src/io/polygon_soup.h -nt "$o" ] || [ src/io/ply_stream.h -nt "$o" ]; then
    clang++-14 "${flags[@]/-fsanitize=fuzzer,address,undefined/-fsanitize=fuzzer-no-link,address,undefined}" -c "src/io/$s.cpp" -o "$o" &
    builds+=($!)
  fi
  objs+=("$o")
done
wait_builds
for f in "${formats[@]}"; do
  extra=()
  [ "$f" = plystream ] && extra=(src/block/partition.cpp)  # the blocks' code ranges, read from the file
  clang++-14 "${flags[@]}" "fuzz/fuzz_$f.cpp" "${extra[@]}" "${objs[@]}" -lfmt -o "$out/fuzz_$f" &
  builds+=($!)
done
wait_builds

# No release of freed memory to the OS: on a loaded machine its madvise calls stalled for
# over 10 s and were reported as timeouts (tests/data/robust/fuzz/README.md).
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_release_to_os_interval_ms=-1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
run() {
  local f=$1 corpus="$out/corpus/$1" found="$out/findings/$1" ext=${1%stream}  # plystream: the PLY seeds
  mkdir -p "$corpus" "$found"
  # Seeds: every valid and invalid test file of that format (copied: the fuzzer adds to it).
  for seed in tests/data/io/*."$ext" tests/data/robust/*."$ext" tests/data/robust/fuzz/*."$ext"; do
    [ -f "$seed" ] && cp -n "$seed" "$corpus/" || true
  done
  "$out/fuzz_$f" "$corpus" -dict="fuzz/$ext.dict" -max_total_time="$seconds" -max_len=16384 \
    -timeout=30 -rss_limit_mb=2048 -malloc_limit_mb=1024 -print_final_stats=1 \
    -artifact_prefix="$found/" >"$out/logs/$f.log" 2>&1
}
status=0
pids=()
names=()
for f in "${formats[@]}"; do
  while (( $(jobs -rp | wc -l) >= jobs )); do wait -n || true; done
  run "$f" &
  pids+=($!)
  names+=("$f")
done
for i in "${!pids[@]}"; do
  if ! wait "${pids[$i]}"; then status=1; fi
done
for f in "${formats[@]}"; do
  log="$out/logs/$f.log"
  runs=$(awk '/stat::number_of_executed_units/{print $2}' "$log")
  rate=$(awk '/stat::average_exec_per_sec/{print $2}' "$log")
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | awk '{print $2}' || true)
  ft=$(grep -o 'ft: [0-9]*' "$log" | tail -1 | awk '{print $2}' || true)
  corp=$(ls "$out/corpus/$f" | wc -l)
  nfind=$(ls "$out/findings/$f" | wc -l)
  echo "fuzz_$f: ${runs:-?} runs, ${rate:-?} exec/s, cov ${cov:-?}, ft ${ft:-?}, corpus $corp, findings $nfind (log $log)"
  (( nfind == 0 )) || status=1
done
exit $status
