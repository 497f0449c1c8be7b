"""Conveniences on the records: phases, interpolation, to_dict and to_pandas."""

import numpy as np

from . import _nsprc


def _run_to_dict(self):
    """The record as plain Python data: status, message, and its results' arrays."""
    out = {"command": self.command, "ok": self.ok, "status": self.status,
           "message": self.message, "seconds": self.seconds, "model": self.model.name}
    for name in getattr(type(self), "_fields", ()):
        out[name] = getattr(self, name)
    return out


def _to_pandas(self):
    """The iPRC as a pandas DataFrame: t, phase and one column per state (needs pandas)."""
    import pandas as pd
    names = [s["name"] for s in self.model.states]
    frame = pd.DataFrame(self.iprc.z, columns=names)
    frame.insert(0, "phase", self.iprc.t / self.cycle.period)
    frame.insert(0, "t", self.iprc.t)
    return frame


def install():
    run = _nsprc.IprcRun
    run.t = property(lambda self: self.iprc.t, doc="Time since phase zero of each sample")
    run.z = property(lambda self: self.iprc.z, doc="z at each sample (rows), per state (columns)")
    run.phase = property(lambda self: self.iprc.t / self.cycle.period,
                         doc="Phase of each sample, t / period, in [0, 1]")
    run.event = property(lambda self: self.iprc.event,
                         doc="The event index of the two samples at each event, else -1")
    run.period = property(lambda self: self.cycle.period, doc="The cycle's period")
    run.__call__ = lambda self, t: _iprc_call_run(self, t)
    run._fields = ("t", "phase", "z", "event", "period")
    run.to_pandas = _to_pandas
    _nsprc.CycleRun.period = property(lambda self: self.cycle.period)
    _nsprc.CycleRun.multipliers = property(lambda self: self.cycle.multipliers)
    _nsprc.CycleRun.x0 = property(lambda self: self.cycle.x0)
    _nsprc.CycleRun.t = property(lambda self: self.cycle.t)
    _nsprc.CycleRun.x = property(lambda self: self.cycle.x)
    _nsprc.CycleRun._fields = ("period", "multipliers", "x0", "t", "x", "events")
    _nsprc.RunRecord.to_dict = _run_to_dict


def _iprc_call_run(self, t):
    """z at times t since phase zero (scalar or array), linear between samples, periodic."""
    period = self.cycle.period
    ts = np.mod(np.asarray(t, dtype=float), period)
    t_samples, z = self.iprc.t, self.iprc.z
    return np.stack([np.interp(ts, t_samples, z[:, i]) for i in range(z.shape[1])], axis=-1)
