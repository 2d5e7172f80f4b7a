"""The robustness campaign's sets, as `robustness.toml` beside this file defines them for every reader: the FMU
campaign (ims_batch.robustness), its metrics (robust_metrics) and the physics harness of the controller's own
tests (physics/ims-control/examples/evaluate/harness.rs reads the same file)."""

import pathlib
import tomllib

SETS = tomllib.loads(pathlib.Path(__file__).with_name("robustness.toml").read_text())
