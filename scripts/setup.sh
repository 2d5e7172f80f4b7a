#!/usr/bin/env bash
# Installs what the project needs and is missing, then checks that every tool it needs actually runs.
# What is needed, and which package provides it, is listed once in scripts/tools.tsv.
#
#   bash scripts/setup.sh           the main job's needs (scripts/run.sh): git, python3-venv, cargo-about
#                                   (the licence texts in the FMUs) and a .venv with requirements.txt
#   bash scripts/setup.sh --all     also the test command's (scripts/test.sh): the cross linkers, wine,
#                                   qemu, libclang, the Rust cross targets, cargo-zigbuild and
#                                   requirements-test.txt
#   bash scripts/setup.sh --check   installs nothing; runs the checks and names what is missing
#
# It assumes Debian 12 with a Rust toolchain (rustup), Python 3 and a C compiler. Safe to run again: it
# installs only what does not pass its check. Debian packages go through apt-get (sudo when not root).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"

all=0
check_only=0
for arg in "$@"; do
    case "$arg" in
        --all) all=1 ;;
        --check) check_only=1 ;;
        -h | --help) sed -n '2,14p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) echo "[setup] unknown option '$arg' (use --all, --check)" >&2; exit 2 ;;
    esac
done

say() { printf '[setup] %s\n' "$*"; }

# The rows of tools.tsv this run is responsible for: name, from, package, check.
rows=()
while IFS=$'\t' read -r name group from package check; do
    case "$name" in '' | '#'*) continue ;; esac
    [ "$group" = run ] || [ "$all" -eq 1 ] || continue
    rows+=("$name"$'\t'"$from"$'\t'"$package"$'\t'"$check")
done <scripts/tools.tsv

passes() { bash -c "$1" >/dev/null 2>&1; }

if [ "$check_only" -eq 0 ]; then
    apt=()
    targets=()
    crates=()
    for row in "${rows[@]}"; do
        IFS=$'\t' read -r name from package check <<<"$row"
        passes "$check" && continue
        case "$from" in
            apt) [[ " ${apt[*]} " == *" $package "* ]] || apt+=("$package") ;;
            rustup) targets+=("$package") ;;
            cargo) crates+=("$package") ;;
        esac
    done
    if [ "${#apt[@]}" -gt 0 ]; then
        say "installing Debian packages: ${apt[*]}"
        SUDO=""
        [ "$(id -u)" -eq 0 ] || SUDO="sudo"
        $SUDO apt-get update -qq
        DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${apt[@]}" >/dev/null
    fi
    if [ "${#targets[@]}" -gt 0 ]; then
        say "adding Rust targets to the toolchain of rust-toolchain.toml: ${targets[*]}"
        rustup target add "${targets[@]}" >/dev/null
    fi
    for crate in "${crates[@]}"; do
        say "installing $crate (cargo install --locked; a few minutes)"
        # The package field may carry cargo install's options (cargo-about needs --features cli).
        # shellcheck disable=SC2086
        cargo install --locked --quiet $crate
    done

    if [ ! -x .venv/bin/python ]; then
        say "creating the Python virtual environment .venv"
        python3 -m venv .venv
    fi
    # Reinstall only when the requirements change: the stamp holds their hash.
    req=requirements.txt
    [ "$all" -eq 0 ] || req=requirements-test.txt
    want="$(cat requirements.txt "$req" | sha256sum | cut -d' ' -f1)"
    stamp=".venv/.ims-${req%.txt}"
    if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
        say "installing Python packages into .venv ($req)"
        .venv/bin/python -m pip install -q --disable-pip-version-check -r "$req"
        echo "$want" >"$stamp"
    fi
fi

failed=0
for row in "${rows[@]}"; do
    IFS=$'\t' read -r name from package check <<<"$row"
    if ! passes "$check"; then
        case "$from" in
            apt) how="Debian package '$package' (apt-get install $package)" ;;
            rustup) how="Rust target '$package' (rustup target add $package)" ;;
            cargo) how="'$package' (cargo install --locked $package)" ;;
            pip) how="Python package $package in .venv" ;;
            *) how="$package, which set-up cannot install: install it first" ;;
        esac
        printf '[setup] %s does not run: `%s` failed. It comes from %s.\n' "$name" "$check" "$how" >&2
        failed=1
    fi
done
if [ "$failed" -ne 0 ]; then
    if [ "$check_only" -eq 1 ]; then
        echo "[setup] stopped: bash scripts/setup.sh $([ "$all" -eq 1 ] && echo --all) installs what is named above" >&2
    else
        echo "[setup] stopped: the installation did not provide what is named above (PATH=$PATH)" >&2
    fi
    exit 1
fi
scope="the main job"
[ "$all" -eq 0 ] || scope="the main job and the tests"
say "ready for $scope: ${#rows[@]} tools of scripts/tools.tsv run ($(cargo --version | cut -d' ' -f2), fmpy $(.venv/bin/python -c 'import fmpy; print(fmpy.__version__)'))"
