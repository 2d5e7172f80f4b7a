#!/usr/bin/env bash
# The main job, from a fresh clone: installs what is missing for it (scripts/setup.sh: git, python3-venv,
# .venv with requirements.txt), builds and packages the three FMUs for this host and the closed loop's SSP,
# and co-simulates the paper's three cases with fmpy (Gauss-Seidel and Jacobi masters), writing CSVs, the
# figures of the paper's Figures 4-10 and a results table under results/. Cargo stays quiet unless
# something fails; on an unchanged tree nothing is rebuilt.
# All platforms: `bash scripts/setup.sh --all && cargo run --release -p fmu-build -- --all-platforms`.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

bash scripts/setup.sh
echo "[run] building and packaging the FMUs (target/fmu)"
t0=$(date +%s.%N)
cargo run --release --locked -q -p fmu-build
echo "[run] FMUs ready after $(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }') s in cargo"
echo "[run] co-simulating the paper's cases"
.venv/bin/python tools/reproduce.py --out results "$@"
