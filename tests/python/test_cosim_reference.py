"""ims_cosim.run (FMUs reused through fmi2Reset, the scenario tabled, raw calls writing in place) against a
plain reference master written here: fresh instances per run, fmpy's high-level calls, one value at a
time. Every column must agree to the bit, whatever ran before in the same process."""

import shutil

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from ims_cosim import run
from ims_cosim.cosim import COLUMNS


class Slave:
    def __init__(self, path, name):
        md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.v = {v.name: v for v in md.modelVariables}
        self.f = FMU2Slave(
            guid=md.guid, unzipDirectory=self.dir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name
        )
        self.f.instantiate()

    def set(self, name, value):
        v = self.v[name]
        if v.type == "Integer":
            self.f.setInteger([v.valueReference], [int(value)])
        else:
            self.f.setReal([v.valueReference], [float(value)])

    def get(self, name):
        v = self.v[name]
        return float(
            self.f.getInteger([v.valueReference])[0] if v.type == "Integer" else self.f.getReal([v.valueReference])[0]
        )

    def close(self):
        self.f.terminate()
        self.f.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def reference(fmu_dir, case, mode, master, plant, sensor=lambda y: list(y), h=0.005, stop=1.0):
    s, c, p = (
        Slave(fmu_dir / f"{i}.fmu", n) for i, n in (("ImsScenario", "s"), ("ImsController", "c"), ("ImsPlant", "p"))
    )
    try:
        s.set("case", case)
        c.set("mode", mode)
        for k, v in plant.items():
            p.set(k, v)
        for f in (s, c, p):
            f.f.setupExperiment(startTime=0.0)
            f.f.enterInitializationMode()
        p.set("F_ext", s.get("F_ext"))
        m = sensor([p.get(k) for k in ("x", "x_dot", "P1", "P2")])
        for k, v in zip(("x", "x_dot", "P1", "P2"), m):
            c.set(k, v)
        c.set("x_d", s.get("x_d"))
        for f in (s, c, p):
            f.f.exitInitializationMode()
        n = int(round(stop / h))
        rows, t = [], 0.0

        def sample():
            rows.append(
                [t]
                + [s.get(k) for k in ("x_d", "x_d_dot", "F_ext")]
                + [p.get(k) for k in ("x", "x_dot", "P1", "P2")]
                + [c.get(k) for k in COLUMNS[8:]]
            )

        sample()
        for k in range(n):
            u1, u2, fe, xd = c.get("u_v1"), c.get("u_v2"), s.get("F_ext"), s.get("x_d")
            if master == "jacobi":
                if k > 0:
                    m = sensor([p.get(q) for q in ("x", "x_dot", "P1", "P2")])
                for q, v in zip(("u_v1", "u_v2", "F_ext"), (u1, u2, fe)):
                    p.set(q, v)
                for q, v in zip(("x", "x_dot", "P1", "P2", "x_d"), list(m) + [xd]):
                    c.set(q, v)
                for f in (p, c, s):
                    f.f.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            else:
                for q, v in zip(("u_v1", "u_v2", "F_ext"), (u1, u2, fe)):
                    p.set(q, v)
                p.f.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                s.f.doStep(currentCommunicationPoint=t, communicationStepSize=h)
                m = sensor([p.get(q) for q in ("x", "x_dot", "P1", "P2")])
                for q, v in zip(("x", "x_dot", "P1", "P2", "x_d"), list(m) + [s.get("x_d")]):
                    c.set(q, v)
                c.f.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            t += h
            sample()
    finally:
        for f in (s, c, p):
            f.close()
    return np.array(rows)


class Delay2:
    """A two-sample delay line."""

    def __init__(self):
        self.line = []

    def __call__(self, y):
        self.line.append(list(y))
        return self.line[max(0, len(self.line) - 3)]


@pytest.mark.parametrize(
    "case, mode, master, plant",
    [
        (1, 1, "gauss-seidel", {}),
        (2, 3, "jacobi", {"m": 480.0, "tolerance": 1e-9}),
        (3, 1, "jacobi", {}),
    ],
)
def test_harness_equals_the_reference_master(controller_fmu, case, mode, master, plant):
    fmu_dir = controller_fmu.parent
    run(3, mode=2, master="jacobi", fmu_dir=fmu_dir, stop=0.3, plant={"m": 300.0})  # something else first
    d = run(case, mode=mode, master=master, plant=plant, fmu_dir=fmu_dir, stop=1.0)
    ref = reference(fmu_dir, case, mode, master, plant)
    got = np.column_stack([d[k] for k in COLUMNS])
    assert np.array_equal(got, ref), f"max difference {np.max(np.abs(got - ref))}"


@pytest.mark.parametrize("master", ["gauss-seidel", "jacobi"])
def test_harness_sensor_hook_equals_the_reference(controller_fmu, master):
    fmu_dir = controller_fmu.parent
    ref = reference(fmu_dir, 1, 1, master, {}, sensor=Delay2())
    d = run(1, mode=1, master=master, fmu_dir=fmu_dir, stop=1.0, sensor=Delay2())
    got = np.column_stack([d[k] for k in COLUMNS])
    assert np.array_equal(got, ref), f"max difference {np.max(np.abs(got - ref))}"
