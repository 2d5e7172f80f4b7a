"""The packaged FMUs tell builds apart: their `version` is the workspace version and the latest CHANGELOG
section, target/fmu/MANIFEST.json lists each one's version, GUID, commit, platforms and SHA-256, and each
carries the licence texts of the crates in its binaries for every platform it has."""

import hashlib
import json
import re
import tomllib
import zipfile

import pytest
from conftest import FMU_DIR, ROOT
from fmpy import read_model_description

IDS = ["ImsScenario", "ImsPlant", "ImsController"]


def workspace_version():
    return tomllib.loads((ROOT / "Cargo.toml").read_text())["workspace"]["package"]["version"]


def latest_changelog_section():
    for m in re.finditer(r"^## \[([^\]]+)\]", (ROOT / "CHANGELOG.md").read_text(), re.M):
        if m.group(1) != "Unreleased":
            return m.group(1)
    return None


@pytest.fixture(scope="module")
def manifest():
    path = FMU_DIR / "MANIFEST.json"
    if not path.exists():
        pytest.fail(f"{path} is missing: `cargo run --release -p fmu-build` writes it")
    return json.loads(path.read_text())


@pytest.mark.parametrize("ident", IDS)
def test_fmu_version_is_the_workspace_version_and_the_latest_changelog_section(ident):
    md = read_model_description(str(FMU_DIR / f"{ident}.fmu"))
    assert md.version == workspace_version() == latest_changelog_section()
    assert f"fmu-build {md.version} (commit " in md.generationTool


@pytest.mark.parametrize("ident", IDS)
def test_manifest_describes_the_archive(manifest, ident):
    path = FMU_DIR / f"{ident}.fmu"
    (entry,) = [e for e in manifest["fmus"] if e["modelIdentifier"] == ident]
    md = read_model_description(str(path))
    assert entry["version"] == md.version == manifest["version"]
    assert entry["guid"] == md.guid
    assert entry["sha256"] == hashlib.sha256(path.read_bytes()).hexdigest()
    assert entry["commit"] in md.generationTool
    with zipfile.ZipFile(path) as z:
        platforms = sorted({n.split("/")[1] for n in z.namelist() if n.startswith("binaries/") and n.count("/") == 2})
    assert sorted(entry["platforms"]) == platforms


@pytest.mark.parametrize("ident", IDS)
def test_every_platform_has_the_licence_texts_of_its_crates(ident):
    with zipfile.ZipFile(FMU_DIR / f"{ident}.fmu") as z:
        names = z.namelist()
        platforms = sorted({n.split("/")[1] for n in names if n.startswith("binaries/") and n.count("/") == 2})
        texts = {n: z.read(n).decode() for n in names if n.startswith("documentation/licenses/third-party")}
        html = z.read("documentation/index.html").decode()
    if "documentation/licenses/third-party.txt" in texts:
        assert len(texts) == 1
    else:
        assert sorted(texts) == [f"documentation/licenses/third-party-{p}.txt" for p in platforms]
    for name, text in texts.items():
        assert name.removeprefix("documentation/") in html, "index.html links it"
        # Crates every FMU links: the state encoding, the GUID hash and serde, each with a licence text.
        for crate in ("postcard", "sha2", "serde"):
            assert re.search(rf"^Used by: .*\b{crate} \d", text, re.M), (name, crate)
        assert "Permission is hereby granted" in text
