#!/usr/bin/env bash
# The lint gates (run by .ci/run before the tests): Rust formatting (rustfmt.toml, max_width 120) of the
# workspace and of the embedded crate, clippy with every warning an error, the API docs with every
# warning an error, and ruff (check and format) for the Python tools and tests (pyproject.toml).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

echo "[lint] cargo fmt --check"
cargo fmt --all --check
(cd embedded/ims-control-m4 && cargo fmt --check)
echo "[lint] cargo clippy --workspace --all-targets -D warnings"
cargo clippy --locked -q --workspace --all-targets -- -D warnings
echo "[lint] cargo doc --workspace --no-deps, warnings denied"
RUSTDOCFLAGS="-D warnings" cargo doc --locked -q --workspace --no-deps
echo "[lint] ruff check, ruff format --check"
.venv/bin/ruff check -q .
.venv/bin/ruff format --check -q .
