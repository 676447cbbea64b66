#!/usr/bin/env bash
# Builds mrfmesh (installing what is missing) and runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
# The Python module (python/tests: API, equality with the CLI, pictures) from the build tree.
MRFMESH_BUILD_DIR=build /usr/bin/python3 -m pytest -q -p no:cacheprovider python/tests
