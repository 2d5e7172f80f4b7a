"""Small helpers over fmpy's FMU2Slave for the tests."""

import shutil
import threading
from ctypes import CFUNCTYPE, c_char_p, c_int, c_void_p, cast

from fmpy import calloc, extract, free, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

# The FMUs call the logger with the format "%s" and the message as its one variadic argument. ctypes
# cannot receive varargs, but on x86_64 a pointer passed as the first variadic argument arrives exactly
# like a sixth fixed pointer argument, so this fixed-arity callback reads it. (fmpy's own logger proxy
# keeps one process-wide target, which cannot give each instance its own record.)
_LOGGER6 = CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p, c_char_p)
_ALIVE = []  # callbacks must outlive every instance that may still call them


def recording_callbacks(sink):
    """Callbacks whose logger appends (status, category, message) to `sink`; it also records the format
    string, which must always be "%s"."""

    def log(env, name, status, category, fmt, arg):
        message = arg.decode() if fmt == b"%s" and arg is not None else f"<format {fmt!r}>"
        sink.append((status, category.decode() if category else "<NULL>", message))

    thunk = _LOGGER6(log)
    cb = fmi2CallbackFunctions()
    cb.logger = cast(thunk, fmi2CallbackLoggerTYPE)
    cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
    cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
    _ALIVE.append((thunk, log, cb))
    return cb


class Slave:
    """One instance of a packaged FMU, with variables addressed by name."""

    def __init__(self, path, name="instance", logging=False, unzipdir=None):
        self.md = read_model_description(str(path))
        self._own_dir = unzipdir is None
        self.dir = unzipdir or extract(str(path))
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.messages = []
        self._lock = threading.Lock()
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self._callbacks = recording_callbacks(self.messages)
        self.fmu.instantiate(loggingOn=logging, callbacks=self._callbacks)

    def vr(self, name):
        return self.vars[name].valueReference

    def set(self, **values):
        for name, value in values.items():
            v = self.vars[name]
            if v.type == "Real":
                self.fmu.setReal([v.valueReference], [float(value)])
            elif v.type == "Integer":
                self.fmu.setInteger([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [bool(value)])
            else:
                self.fmu.setString([v.valueReference], [str(value)])

    def set_status(self, name, value):
        """fmi2SetReal of one variable; returns the status instead of raising on fmi2Discard/fmi2Error."""
        try:
            self.fmu.setReal([self.vr(name)], [float(value)])
            return 0
        except FMICallException as e:
            return e.status

    def get(self, *names):
        out = []
        for name in names:
            v = self.vars[name]
            if v.type == "Real":
                out.append(self.fmu.getReal([v.valueReference])[0])
            elif v.type == "Integer":
                out.append(self.fmu.getInteger([v.valueReference])[0])
            else:
                out.append(self.fmu.getBoolean([v.valueReference])[0])
        return out if len(out) > 1 else out[0]

    def init(self, start=0.0, stop=None, tolerance=None, **params):
        self.set(**params)
        self.fmu.setupExperiment(tolerance=tolerance, startTime=start, stopTime=stop)
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def init_refused(self, **params):
        """Sets `params` and initializes, which must fail; returns the error messages the FMU logged."""
        self.set(**params)
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        try:
            self.fmu.exitInitializationMode()
        except FMICallException:
            return [m[2] for m in self.messages if m[0] >= 3]
        raise AssertionError(f"initialization with {params} succeeded")

    def close(self):
        try:
            self.fmu.terminate()
        except Exception:
            pass
        self.fmu.freeInstance()
        if self._own_dir:
            shutil.rmtree(self.dir, ignore_errors=True)
