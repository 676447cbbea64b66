#!/usr/bin/env bash
# Quality benchmark (bench/README.md, "Quality benchmark: mrfmesh against peer denoisers"): builds mrfmesh in a separate Release tree
# (build-bench, so it does not disturb build/) and runs bench/quality.py with Debian's python.
# Usage: bash bench/quality.sh [quality.py options...]   e.g. --fandisk PATH --repeats 1
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build-bench}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j2 --target mrfmesh >/dev/null
exec /usr/bin/python3 bench/quality.py --mrfmesh "$BUILD_DIR/mrfmesh" "$@"
