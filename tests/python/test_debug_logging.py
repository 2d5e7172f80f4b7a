"""fmi2SetDebugLogging through the C ABI of each packaged FMU: with categories, exactly those categories
are output (FMI 2.0: "only debug messages according to the categories argument shall be output"); errors
are always reported."""

import pytest
from fmu_util import Slave

IDS = ["ImsScenario", "ImsPlant", "ImsController"]


def _steps(s, t0, n, h=0.005):
    for k in range(n):
        s.fmu.doStep(t0 + k * h, h)


@pytest.fixture(params=IDS)
def fmu(request):
    from conftest import fmu_path

    return fmu_path(request.param)


def test_instantiated_with_logging_on_then_narrowed_to_warnings(fmu):
    s = Slave(fmu, logging=True)
    s.fmu.setDebugLogging(True, ["logStatusWarning"])
    s.messages.clear()
    s.init()
    _steps(s, 0.0, 10)
    assert {m[1] for m in s.messages} <= {"logStatusWarning"}, s.messages[:5]
    s.close()


def test_on_with_one_category_outputs_only_that_one_and_off_stops_it(fmu):
    s = Slave(fmu, logging=False)
    s.fmu.setDebugLogging(True, ["logCalls"])
    s.init()
    _steps(s, 0.0, 3)
    seen = {m[1] for m in s.messages}
    assert seen == {"logCalls"}, seen
    s.fmu.setDebugLogging(False, ["logCalls"])
    s.messages.clear()
    _steps(s, 0.015, 3)
    assert s.messages == []
    s.fmu.setDebugLogging(True, [])
    _steps(s, 0.03, 1)
    assert "logCalls" in {m[1] for m in s.messages}, "all categories on"
    s.fmu.setDebugLogging(False, [])
    s.messages.clear()
    _steps(s, 0.035, 3)
    assert s.messages == []
    s.close()


def test_errors_are_reported_whatever_the_categories(fmu):
    s = Slave(fmu, logging=True)
    s.fmu.setDebugLogging(True, ["logEvents"])
    s.messages.clear()
    # A call out of sequence (a step before initialization) is an error with a message.
    from fmpy.fmi1 import FMICallException

    with pytest.raises(FMICallException):
        s.fmu.doStep(0.0, 0.005)
    assert any(m[0] >= 3 and "illegal call sequence" in m[2] for m in s.messages), s.messages
    s.close()
