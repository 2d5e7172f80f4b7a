"""Shared fixtures of the Python tests: they drive the packaged FMUs in target/fmu with fmpy."""

import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "target" / "fmu"
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
sys.path.insert(0, str(ROOT / "tools"))


def fmu_path(identifier: str) -> pathlib.Path:
    p = FMU_DIR / f"{identifier}.fmu"
    if not p.exists():
        pytest.fail(f"{p} is missing: build it with `cargo run --release -p fmu-build` (scripts/test.sh does)")
    return p


@pytest.fixture(scope="session")
def scenario_fmu():
    return fmu_path("ImsScenario")


@pytest.fixture(scope="session")
def plant_fmu():
    return fmu_path("ImsPlant")


@pytest.fixture(scope="session")
def controller_fmu():
    return fmu_path("ImsController")
