"""Two builds of the same source give byte-identical archives."""
import hashlib
import subprocess

from conftest import FMU_DIR, ROOT


def digest(ident):
    return hashlib.sha256((FMU_DIR / f"{ident}.fmu").read_bytes()).hexdigest()


def test_rebuilding_gives_byte_identical_archives():
    first = {i: digest(i) for i in ("ImsScenario", "ImsPlant", "ImsController")}
    # Throw away the scenario's compiled library so that it really is compiled again.
    subprocess.run(["cargo", "clean", "--release", "-p", "ims-scenario-fmu"], cwd=ROOT, check=True)
    subprocess.run(["cargo", "run", "--release", "--locked", "-p", "fmu-build"], cwd=ROOT, check=True,
                   capture_output=True)
    assert {i: digest(i) for i in first} == first


def test_fmu_build_names_an_unknown_fmu():
    r = subprocess.run(["cargo", "run", "--release", "--locked", "-q", "-p", "fmu-build", "--", "NoSuchFmu"],
                       cwd=ROOT, capture_output=True, text=True)
    assert r.returncode != 0
    assert "unknown FMU 'NoSuchFmu'" in r.stderr and "ImsController" in r.stderr
