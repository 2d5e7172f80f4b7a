"""Co-simulation of the three packaged FMUs (ImsScenario -> ImsController <-> ImsPlant) over fmpy."""

from .cosim import MASTERS, run  # noqa: F401
