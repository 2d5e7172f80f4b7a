"""examples/own_cylinder.py: a user's cylinder from its datasheet and their own trajectory and load, run
through `fmu-build parameter-set` and `ims_cosim.run` with x_d(t), F_ext(t) and the .ssv files."""

import sys

import numpy as np
import pytest
from conftest import ROOT

sys.path.insert(0, str(ROOT / "examples"))
import own_cylinder as example  # noqa: E402

from ims_cosim import run  # noqa: E402
from ims_cosim.ssv import read_ssv  # noqa: E402


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    out = tmp_path_factory.mktemp("own")
    return out, example.main(["--out", str(out)])


def test_the_example_tracks_its_move_without_a_fault(result):
    _, r = result
    t, e = r["t"], np.abs(r["x"] - r["x_r"])
    assert int((r["fault"] != 0).sum()) == 0
    assert abs(r["x"][-1] - example.X1) < 1e-4, "settled at the end of the move"
    # A consistent start: before the load arrives at 0.2 s the piston does not move at all.
    assert float(e[t < example.T_LOAD].max()) < 1e-6
    assert float(e.max()) < 1e-3
    assert float(np.max(np.abs(np.diff(t) - example.T_S))) < 1e-12, "steps at the controller's T_s"


def test_the_parameter_sets_start_the_plant_at_the_controllers_rod_pressure(result):
    out, _ = result
    ctrl, plant = read_ssv(out / "ImsController.ssv"), read_ssv(out / "ImsPlant.ssv")
    assert plant["P2_0"] == ctrl["p2_hold"] == ctrl["base_p2"] == 31e5
    assert plant["x0"] == example.X0 and ctrl["T_s"] == example.T_S
    assert ctrl["kv2"] == plant["kv2"] == 3.5e-7
    assert ctrl["kv1"] == pytest.approx(40 / 6e4 / np.sqrt(35e5), rel=1e-15)


def test_the_old_start_pressure_moved_the_piston_before_the_load(result):
    out, _ = result
    plant = {**read_ssv(out / "ImsPlant.ssv"), "P2_0": 2e6}
    r = run(
        x_d=example.x_d,
        F_ext=example.F_ext,
        h=example.T_S,
        stop=0.2,
        master="jacobi",
        controller=out / "ImsController.ssv",
        plant=plant,
    )
    # Measured: 0.082 mm with P2_0 = 20 bar against the controller's 31 bar.
    assert float(np.max(np.abs(r["x"] - r["x_r"]))) > 1e-5


def test_imsscenario_case_4_from_the_ssv_gives_the_same_loop(result):
    out, r = result
    s = read_ssv(out / "ImsScenario.ssv")
    assert s["case"] == 4 and s["x_end"] == example.X1 and s["F_load"] == example.LOAD
    r4 = run(
        scenario=out / "ImsScenario.ssv",
        h=example.T_S,
        stop=4.0,
        master="jacobi",
        controller=out / "ImsController.ssv",
        plant=out / "ImsPlant.ssv",
    )
    assert float(np.max(np.abs(r4["x_d"] - r["x_d"]))) < 1e-12
    assert float(np.max(np.abs(r4["F_ext"] - r["F_ext"]))) == 0.0
    assert float(np.max(np.abs(r4["x"] - r["x"]))) < 1e-9


def test_run_needs_a_reference_and_a_stop_time():
    with pytest.raises(ValueError, match="stop is required"):
        run(x_d=0.1)
    with pytest.raises(ValueError, match="x_d"):
        run(stop=0.1)
