#!/usr/bin/env bash
# Builds mrfmesh (installing what is missing) and runs the demo on the built-in cube.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build/mrfmesh demo -o mrfmesh-demo "$@"
# Pictures (README figures) of the demo cube and fandisk: mrfmesh-demo/images/*.png.
PYTHONPATH=build/python /usr/bin/python3 -m mrfmesh.render demo --dir mrfmesh-demo --out mrfmesh-demo/images
