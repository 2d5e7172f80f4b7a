"""scripts/tools.tsv and scripts/setup.sh: one table of external commands, checks that run them."""

import os
import pathlib
import subprocess

from conftest import ROOT
from external import TOOLS, provider

SETUP = ROOT / "scripts" / "setup.sh"
HOME = pathlib.Path.home()


def _toolchain_path():
    cargo_home = pathlib.Path(os.environ.get("CARGO_HOME", HOME / ".cargo"))
    return [str(cargo_home / "bin"), str(ROOT / ".venv" / "bin")]


def _check(path_dirs):
    env = {"HOME": str(HOME), "PATH": ":".join(path_dirs)}
    for var in ("CARGO_HOME", "RUSTUP_HOME"):
        if var in os.environ:
            env[var] = os.environ[var]
    return subprocess.run(
        ["/bin/bash", str(SETUP), "--all", "--check"], env=env, cwd=ROOT, capture_output=True, text=True, timeout=300
    )


def test_table_rows_name_where_each_tool_comes_from():
    assert {
        "wine",
        "wineboot",
        "wineserver",
        "qemu-aarch64",
        "qemu-system-arm",
        "x86_64-w64-mingw32-gcc",
        "aarch64-linux-gnu-gcc",
        "cargo-zigbuild",
        "zig",
    } <= set(TOOLS)
    for name, (group, source, package, check) in TOOLS.items():
        assert group in {"run", "test"}, name
        assert source in {"apt", "rustup", "cargo", "pip", "toolchain"}, name
        assert package and check, name
    assert provider("wine") == "Debian package wine (bash scripts/setup.sh --all installs it)"


def test_check_passes_with_only_the_system_directories_the_toolchain_and_the_venv():
    r = _check(["/usr/local/sbin", "/usr/local/bin", "/usr/sbin", "/usr/bin", "/sbin", "/bin", *_toolchain_path()])
    assert r.returncode == 0, r.stdout + r.stderr
    assert "ready for the main job and the tests" in r.stdout


def test_check_names_the_command_and_its_package_when_one_is_missing(tmp_path):
    # /usr/bin without wine's commands: what a machine with the wine64 package alone looks like.
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    for entry in pathlib.Path("/usr/bin").iterdir():
        if not entry.name.startswith("wine"):
            (bin_dir / entry.name).symlink_to(entry)
    r = _check([str(bin_dir), *_toolchain_path()])
    assert r.returncode == 1, r.stdout + r.stderr
    for name in ("wine", "wineserver", "wineboot"):
        assert f"[setup] {name} does not run:" in r.stderr, r.stderr
    assert "It comes from Debian package 'wine' (apt-get install wine)." in r.stderr
    assert "qemu-aarch64 does not run" not in r.stderr
