#!/usr/bin/env bash
# Thesis ch. 7 experiments (Figs. 7.2-7.15) on the noisy cube, as one table (bench/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh >/dev/null
cmake --build build --target vertex_experiments >/dev/null
for seed in "${@:-1}"; do build/vertex_experiments "$seed"; echo; done
