"""The paper's cases as the tools run them: each case's length, from physics/ims-cases, their one source.

`cases.json` beside this file is generated from the crate by `cargo run -p fmu-build -- --write-descriptions`
(and checked by `cargo test -p fmu-build`), so the Python tools, the native runner and the physics harness run
every case to the same stop time.
"""

import json
import pathlib

_DOC = json.loads(pathlib.Path(__file__).with_name("cases.json").read_text())

# Stop time of each paper case [s], by case number.
STOP = {int(n): float(c["stop"]) for n, c in _DOC["cases"].items()}


def stop_time(case):
    """The length of paper case `case` [s]; ValueError for a case that is not one of the paper's."""
    if case not in STOP:
        raise ValueError(f"case {case!r} is not one of the paper's cases {sorted(STOP)}")
    return STOP[case]
