"""External commands of the tests, looked up in scripts/tools.tsv: the table scripts/setup.sh installs from.

`require(name)` returns the command's path, or fails (skips, where the caller allows it) with the package
that provides it, the same words the set-up uses.
"""

import shutil

import pytest
from conftest import ROOT

TABLE = ROOT / "scripts" / "tools.tsv"


def _rows():
    rows = {}
    for line in TABLE.read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        name, group, source, package, check = line.split("\t")
        rows[name] = (group, source, package, check)
    return rows


TOOLS = _rows()


def provider(name):
    """Where `name` comes from, as a sentence: 'Debian package wine (bash scripts/setup.sh --all)'."""
    if name not in TOOLS:
        raise KeyError(f"{name} is not listed in {TABLE.relative_to(ROOT)}: add it there with its package")
    group, source, package, _ = TOOLS[name]
    setup = "bash scripts/setup.sh" + (" --all" if group == "test" else "")
    kinds = {"apt": "Debian package", "cargo": "cargo package", "rustup": "Rust target", "pip": "Python package"}
    return f"{kinds.get(source, 'prerequisite')} {package} ({setup} installs it)"


def require(name, skip=False):
    """The path of command `name`; a failure naming its package when it is not on PATH."""
    where = provider(name)
    path = shutil.which(name)
    if path is None:
        message = f"{name} is not on PATH: it comes from the {where}"
        if skip:
            pytest.skip(message)
        pytest.fail(message)
    return path
