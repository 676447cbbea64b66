#!/usr/bin/env bash
# Speed benchmark of the sweeps (issue 6; results and profile in bench/README.md, "Speed of the sweeps").
#   bench/perf.sh [--quick]     --quick: no 1M-vertex runs, 3 repetitions instead of 5
# Builds build-perf (Release), runs bench/perf_sweeps (proposals/s, scaling, edge updates/s,
# coupled and default on fandisk), the 1M-vertex memory run under /usr/bin/time -v, and the
# side-by-side whole-process comparison with MeshLab (meshlabserver under xvfb-run) and Open3D:
# median wall time and peak RSS of N runs, printed as ratios to mrfmesh's default pipeline.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build-perf
quick=0; [[ "${1:-}" == --quick ]] && quick=1
reps=5; ((quick)) && reps=3
work=${PERF_WORK:-/tmp/mrfmesh-perf}; mkdir -p "$work"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2 --target mrfmesh perf_sweeps >/dev/null
exe=$build/mrfmesh

if [[ ! -f $work/data/meshes/fandisk.off ]]; then
  tar xzf /usr/share/doc/libcgal-dev/data.tar.gz -C "$work" data/meshes/fandisk.off
fi
fandisk=$work/data/meshes/fandisk.off
"$exe" noise "$fandisk" -o "$work/fandisk_noisy.off" --sigma 0.2 --seed 7 -q
meshes=("$work/fandisk_noisy.off")
if ((!quick)); then
  [[ -f $work/cube408_noisy.off ]] || {
    "$exe" generate cube --n 408 -o "$work/cube408.off" -q
    "$exe" noise "$work/cube408.off" -o "$work/cube408_noisy.off" --sigma 0.2 --seed 7 -q
  }
  meshes+=("$work/cube408_noisy.off")
fi

echo "# machine: $(nproc) cores, $(uptime | sed 's/.*load/load/')"
echo
if ((quick)); then "$build/perf_sweeps" "$fandisk" 129 10; else "$build/perf_sweeps" "$fandisk" 408 20; fi

# Instructions per quadratic proposal (load-independent): callgrind totals of 50 sweeps
# minus 0 sweeps on make_cube(30), over 50 x its vertices. Valgrind (3.19) has no AVX-512:
# under it the batched sweep takes its AVX2 path; MRFMESH_NO_SIMD=1 gives the scalar count.
if command -v valgrind >/dev/null; then
  count() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$build/perf_sweeps" --mem 30 "$1" 1 2>&1 |
    sed -n 's/.*refs: *//p' | tr -d ','; }
  i50=$(count 50); i0=$(count 0); s50=$(MRFMESH_NO_SIMD=1 count 50)
  nv=$("$build/perf_sweeps" --mem 30 0 1 | sed -n 's/^cube n=30: \([0-9]*\) vertices.*/\1/p')
  echo
  echo "instructions per quadratic proposal (callgrind): $(((i50 - i0) / (50 * nv))) (AVX2 batch)," \
    "$(((s50 - i0) / (50 * nv))) (scalar)"
fi

if ((!quick)); then
  echo
  echo "## 1M vertices: 100 vertex sweeps (quadratic, all cores), /usr/bin/time -v"
  echo
  /usr/bin/time -v "$build/perf_sweeps" --mem 408 100 0 2>"$work/time_mem.txt"
  grep -E "Elapsed|Maximum resident" "$work/time_mem.txt"
fi

# median wall seconds and peak kB of `reps` runs of a command (whole process)
measure() {
  local t=() m=() i
  for ((i = 0; i < reps; i++)); do
    /usr/bin/time -f "%e %M" -o "$work/time.txt" "$@" >/dev/null 2>&1 || { echo "FAILED: $*" >&2; echo "nan nan"; return; }
    read -r s k <"$work/time.txt"; t+=("$s"); m+=("$k")
  done
  printf '%s\n' "${t[@]}" | sort -g | sed -n "$(((reps + 1) / 2))p" | tr '\n' ' '
  printf '%s\n' "${m[@]}" | sort -g | sed -n "$(((reps + 1) / 2))p"
}

cat >"$work/open3d_taubin.py" <<'PY'
import sys, open3d as o3d
m = o3d.io.read_triangle_mesh(sys.argv[1])
m = m.filter_smooth_taubin(number_of_iterations=10)
o3d.io.write_triangle_mesh(sys.argv[2], m)
PY

echo
echo "## Side by side (whole process: read, smooth, write; median of $reps runs; ratio = peer / mrfmesh default)"
for mesh in "${meshes[@]}"; do
  name=$(basename "$mesh" .off)
  echo
  echo "### $name ($(sed -n 2p "$mesh" | cut -d' ' -f1) vertices), load: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo
  echo "| run | wall s | peak MB | time ratio | memory ratio |"
  echo "|---|---|---|---|---|"
  declare -A T M
  run() {  # label, command...
    local label=$1; shift
    read -r "T[$label]" "M[$label]" < <(measure "$@")
  }
  run "mrfmesh default" "$exe" smooth "$mesh" -o "$work/out_default.off" -q
  run "mrfmesh 100 coupled sweeps" "$exe" smooth "$mesh" -o "$work/out_coupled.off" -q --method metropolis \
    --prior quadratic --edges linear --iterations 100 --no-early-stop
  run "mrfmesh 100 vertex sweeps" "$exe" smooth "$mesh" -o "$work/out_vertex.off" -q --method metropolis \
    --prior quadratic --iterations 100 --no-early-stop
  run "MeshLab Taubin" xvfb-run -a meshlabserver -i "$mesh" -o "$work/out_taubin.off" -s "$root/bench/peers/meshlab_taubin.mlx"
  run "MeshLab TwoStep" xvfb-run -a meshlabserver -i "$mesh" -o "$work/out_twostep.off" -s "$root/bench/peers/meshlab_twostep.mlx"
  run "Open3D Taubin" /usr/bin/python3 "$work/open3d_taubin.py" "$mesh" "$work/out_o3d.off"
  base_t=${T["mrfmesh default"]}; base_m=${M["mrfmesh default"]}
  for label in "mrfmesh default" "mrfmesh 100 coupled sweeps" "mrfmesh 100 vertex sweeps" "MeshLab Taubin" \
    "MeshLab TwoStep" "Open3D Taubin"; do
    awk -v l="$label" -v t="${T[$label]}" -v m="${M[$label]}" -v bt="$base_t" -v bm="$base_m" \
      'BEGIN { printf "| %s | %.3f | %.1f | %.2f | %.2f |\n", l, t, m / 1024, t / bt, m / bm }'
  done
  unset T M
done
