#!/usr/bin/env bash
# Installs the Debian packages mrfmesh needs (only those missing), then configures and
# builds it in ./build. Non-interactive and idempotent: a second run installs nothing and
# rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libcli11-dev librandom123-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev pkg-config  # tests; pkg-config: the installed mrfmesh.pc is tested
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-matplotlib  # Python module, pictures
  python3-venv python3-pip python3-setuptools python3-wheel  # pip install --no-build-isolation . (tested in a venv)
  libcgal-demo  # test data: fandisk, the thesis's 13k-face model (no GUI: recommends skipped)
  chromium  # the viewer's test renders its page headless
  libopenmpi-dev openmpi-bin  # mrfmesh-mpi (issue 16) and its test with mpirun
  libmetis-dev  # bench/partition_halo: METIS against the Morton curve (issue 16)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The viewer's WebGL library (three.js, pinned in viewer/package-lock.json), embedded at build
# time; Node.js and npm are the machine's.
if [ ! -f viewer/node_modules/three/build/three.min.js ]; then
  if command -v npm >/dev/null; then
    (cd viewer && npm ci --no-audit --no-fund --loglevel=error)
  else
    echo "setup: npm is missing: \`mrfmesh view\` will not be able to write pages" >&2
  fi
fi

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
