"""Where the tools find the project: a checkout of the repository, or an installed wheel.

From a checkout (the package's source is `tools/` of the repository) the FMUs default to the workspace's
`target/fmu` and the native runner is the workspace's `target/release/ims-runner`, built on demand. From an
installed wheel (`pip install ims_fmu_tools-*.whl`, no checkout) the FMUs default to `target/fmu` under the
current directory (`--fmu-dir` names others) and the runner is the binary the wheel installed beside the
interpreter's scripts.
"""

import os
import pathlib
import shutil
import sys
import sysconfig

_HERE = pathlib.Path(__file__).resolve().parent
RUNNER_NAME = "ims-runner" + (".exe" if os.name == "nt" else "")


def checkout_root():
    """The repository's root if this package runs from its source tree, else None."""
    root = _HERE.parents[1]
    if (root / "Cargo.toml").is_file() and (root / "tools" / "ims-runner" / "Cargo.toml").is_file():
        return root
    return None


def project_root():
    """The checkout's root, else the current directory (outputs such as results/ go under it)."""
    return checkout_root() or pathlib.Path.cwd()


def default_fmu_dir():
    return project_root() / "target" / "fmu"


def installed_runner():
    """The ims-runner binary installed with this package (the wheel's scripts), or None."""
    dirs = [sysconfig.get_path("scripts"), str(pathlib.Path(sys.executable).parent)]
    try:
        dirs.append(sysconfig.get_path("scripts", f"{os.name}_user"))
    except KeyError:
        pass
    for d in dirs:
        if d and (pathlib.Path(d) / RUNNER_NAME).is_file():
            return pathlib.Path(d) / RUNNER_NAME
    found = shutil.which(RUNNER_NAME)
    return pathlib.Path(found) if found else None
