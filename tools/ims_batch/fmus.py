"""The packaged FMUs travel with a campaign: their bytes, content-addressed, cached once per worker machine.

The submitting side reads ImsScenario.fmu, ImsController.fmu and ImsPlant.fmu into a bundle
`{"key": sha256 of the set, "files": {name: {"sha256": hex, "data": bytes}}}`, which the campaign submits as
one task of its graph (`checked(bundle)`) that every batch depends on: the scheduler keeps the bytes, one
worker computes the task, every other worker copies its result from a peer once, and if all workers holding
it are lost the scheduler computes it again.
On a worker `materialize(bundle)` writes the set to `<cache>/<key>/<name>` unless it is there, checks every
file against its SHA-256 and returns the directory; the worker's runner loads the FMUs from it. The cache is
$IMS_FMU_CACHE, else $XDG_CACHE_HOME/ims-fmu/fmu, else ~/.cache/ims-fmu/fmu: a second campaign with the same
FMUs writes nothing, one with rebuilt FMUs gets a new directory.
"""

import hashlib
import os
import pathlib
import tempfile
import threading

NAMES = ("ImsScenario.fmu", "ImsController.fmu", "ImsPlant.fmu")


def sha256(data):
    return hashlib.sha256(data).hexdigest()


def set_key(digests):
    """The SHA-256 of a set: over its (name, file SHA-256) pairs in name order."""
    return sha256("".join(f"{n}\0{d}\n" for n, d in sorted(digests.items())).encode())


def bundle(fmu_dir):
    """The bundle of the three FMUs in `fmu_dir` (FileNotFoundError names a missing one)."""
    files = {}
    for name in NAMES:
        path = pathlib.Path(fmu_dir) / name
        if not path.is_file():
            raise FileNotFoundError(f"{path} is missing: build the FMUs with `cargo run --release -p fmu-build`")
        data = path.read_bytes()
        files[name] = {"sha256": sha256(data), "data": data}
    return {"key": set_key({n: f["sha256"] for n, f in files.items()}), "files": files}


def checked(b):
    """Bundle `b` itself once its files match their SHA-256 and its key (ValueError otherwise)."""
    if set_key({n: f["sha256"] for n, f in b["files"].items()}) != b["key"]:
        raise ValueError("FMU bundle: its key is not the SHA-256 of its files")
    for name, f in b["files"].items():
        if sha256(f["data"]) != f["sha256"]:
            raise ValueError(f"FMU bundle: {name} does not match its SHA-256")
    return b


def cache_root():
    if os.environ.get("IMS_FMU_CACHE"):
        return pathlib.Path(os.environ["IMS_FMU_CACHE"])
    base = os.environ.get("XDG_CACHE_HOME") or pathlib.Path.home() / ".cache"
    return pathlib.Path(base) / "ims-fmu" / "fmu"


_READY = {}
_LOCK = threading.Lock()


def _verified(path, digest):
    return path.is_file() and sha256(path.read_bytes()) == digest


def materialize(b, root=None):
    """The directory holding bundle `b`'s FMUs in the cache, written (atomically, per file) if missing or
    corrupt; checked once per process."""
    root = pathlib.Path(root) if root is not None else cache_root()
    d = root / b["key"]
    with _LOCK:
        if _READY.get(b["key"]) == d:
            return d
        checked(b)
        d.mkdir(parents=True, exist_ok=True)
        for name, f in b["files"].items():
            target = d / name
            if _verified(target, f["sha256"]):
                continue
            # Another worker process on this machine may write the same file: each writes its own temporary
            # file and renames it into place (same bytes either way).
            fd, tmp = tempfile.mkstemp(dir=d, prefix=f".{name}.")
            with os.fdopen(fd, "wb") as fh:
                fh.write(f["data"])
            os.replace(tmp, target)
        _READY[b["key"]] = d
    return d
