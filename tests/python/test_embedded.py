"""The no_std control law on a Cortex-M4F: embedded/ims-control-m4 builds for thumbv7em-none-eabihf, runs
1000 updates on qemu-system-arm's MPS2 AN386 (Cortex-M4 with FPU) and reports instructions per update.

This checks that the benchmark runs and that its instruction count is calibrated (a loop of exactly
1 000 000 instructions is counted as 1 000 000); the figures themselves are reported in the README, never
asserted here.
"""

import math
import os
import re
import subprocess

from conftest import ROOT
from external import require

CRATE = ROOT / "embedded" / "ims-control-m4"


def test_cortex_m4f_benchmark_runs_and_its_count_is_calibrated():
    require("qemu-system-arm")
    env = dict(os.environ, CARGO_TARGET_DIR=str(ROOT / "target" / "embedded"))
    # Not --locked: the crate has its own Cargo.lock, which follows ims-control's dependencies as they change.
    r = subprocess.run(
        ["cargo", "run", "--release", "-q"], cwd=CRATE, env=env, capture_output=True, text=True, timeout=900
    )
    assert r.returncode == 0, r.stdout + r.stderr
    cal = re.search(r"calibration: 1000000 instructions counted as (\d+)", r.stdout)
    assert cal and int(cal.group(1)) == 1_000_000, r.stdout
    m = re.search(r"updates=(\d+) ticks=(\d+) instructions_per_update=(\d+) u_sum=(\S+)", r.stdout)
    assert m and int(m.group(1)) == 1000, r.stdout
    assert math.isfinite(float(m.group(4)))
    (ROOT / "target" / "acceptance").mkdir(parents=True, exist_ok=True)
    (ROOT / "target" / "acceptance" / "cortex-m4.txt").write_text(r.stdout)
    print(r.stdout)
