#!/usr/bin/env bash
# The main job, from a fresh clone: installs what is missing (scripts/setup.sh), builds and packages the
# three FMUs, and co-simulates the paper's three cases with fmpy (Gauss-Seidel and Jacobi masters),
# writing CSVs, the figures of the paper's Figures 4-10 and a results table under results/.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

bash scripts/setup.sh
echo "[run] building and packaging the FMUs (target/fmu)"
cargo run --release --locked -p fmu-build
echo "[run] co-simulating the paper's cases"
.venv/bin/python tools/reproduce.py --out results "$@"
