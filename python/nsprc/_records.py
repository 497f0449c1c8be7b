"""Conveniences on the records: shortcuts to their results, phases, interpolation, to_dict and
to_pandas. The results themselves come from the library (the C++ record classes); this adds
names and plain-data views only."""

import numpy as np

from . import _nsprc


_TIME = "in the model's time unit"


def _period_property():
    return property(lambda self: self.cycle.period, doc="The cycle's period, " + _TIME)


def _state_names(record):
    return [s["name"] for s in record.model.states]


def _rows(values, record):
    """A table of one column per state, (0, n) when there is none: a failed cycle's arrays are
    empty, and their shape should not depend on the failure."""
    values = np.asarray(values)
    if values.size == 0:
        return np.empty((0, len(record.model.states)), dtype=values.dtype)
    return values


def _cycle_dict(cycle):
    return {"ok": cycle.ok, "status": cycle.status, "message": cycle.message,
            "period": cycle.period, "x0": cycle.x0, "multipliers": cycle.multipliers,
            "t": cycle.t, "x": cycle.x, "trivial_multiplier_error": cycle.trivial_multiplier_error,
            "closure_residual": cycle.closure_residual}


def _iprc_dict(iprc):
    return {"ok": iprc.ok, "status": iprc.status, "message": iprc.message, "t": iprc.t,
            "z": iprc.z, "event": iprc.event, "z0": iprc.z0,
            "max_normalization_error": iprc.max_normalization_error}


def _bruteforce_dict(bf):
    return {"status": bf.status, "t": bf.t, "z": bf.z, "sample_status": bf.sample_status,
            "side": bf.side, "settled": bf.settled, "eps": bf.eps, "simulations": bf.simulations,
            "periods_integrated": bf.periods_integrated,
            "threads": bf.threads, "interrupted": bf.interrupted, "phases_done": bf.phases_done,
            "unsettled": bf.unsettled, "failed": bf.failed,
            "unperturbed_failed": bf.unperturbed_failed, "first_failure": bf.first_failure,
            "seconds": bf.seconds}


def _to_plain(value):
    """Nested library objects as dicts, inside dicts and lists too; everything else as it is."""
    if isinstance(value, dict):
        return {k: _to_plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_to_plain(v) for v in value]
    if isinstance(value, _nsprc.Cycle):
        return _cycle_dict(value)
    if isinstance(value, _nsprc.Iprc):
        return _iprc_dict(value)
    if isinstance(value, _nsprc.BruteForceIprc):
        return _bruteforce_dict(value)
    return value


def _run_to_dict(self):
    """The record as plain Python data: status, options, files, and its results (numpy arrays
    for the curves and tables, dicts and lists for the rest)."""
    model = self.model  # a copy at each access
    out = {"command": self.command, "ok": self.ok, "status": self.status,
           "message": self.message, "seconds": self.seconds, "model": model.name,
           "parameters": {p["name"]: p["value"] for p in model.parameters},
           "choices": {c["name"]: c["value"] for c in model.choices},
           "options": self.options, "files": self.files}
    for name in getattr(type(self), "_fields", ()):
        out[name] = _to_plain(getattr(self, name))
    return out


def _pandas():
    try:
        import pandas
    except ImportError as e:  # optional: everything else works without it
        raise ImportError("to_pandas() needs pandas (pip install pandas, or apt install "
                          "python3-pandas)") from e
    return pandas


def _frame(columns, states, values):
    """A DataFrame of the named columns, then one column per state from `values` (rows x
    states)."""
    pd = _pandas()
    data = dict(columns)
    values = np.asarray(values)
    for k, name in enumerate(states):
        data[name] = values[:, k]
    return pd.DataFrame(data)


def _iprc_call(self, t):
    """z at times t since phase zero (scalar or array), linear between samples, periodic."""
    if len(self.iprc.t) == 0:
        raise ValueError("no iPRC to interpolate: the run's status is '%s' (%s)"
                         % (self.status, self.message))
    period = self.cycle.period
    ts = np.mod(np.asarray(t, dtype=float), period)
    t_samples, z = self.iprc.t, self.iprc.z
    return np.stack([np.interp(ts, t_samples, z[:, i]) for i in range(z.shape[1])], axis=-1)


def _install_trajectories():
    run = _nsprc.SimulateRun
    run._fields = ("t", "x", "events", "t_end", "final_state", "phase_times", "last_period",
                   "counters")
    run.to_pandas = lambda self: _frame({"t": self.t}, _state_names(self), self.x)
    run.to_pandas.__doc__ = "The trajectory as a DataFrame: t and one column per state."

    run = _nsprc.CycleRun
    run.period = _period_property()
    run.multipliers = property(lambda self: self.cycle.multipliers,
                               doc="Floquet multipliers by decreasing modulus")
    run.x0 = property(lambda self: self.cycle.x0, doc="The state at phase zero")
    run.t = property(lambda self: self.cycle.t, doc="Times of one period from phase zero, " + _TIME)
    run.x = property(lambda self: _rows(self.cycle.x, self), doc="States at those times (N x n)")
    run._fields = ("cycle", "period", "multipliers", "x0", "t", "x", "events")
    run.to_pandas = lambda self: _frame({"t": self.t}, _state_names(self), self.x)
    run.to_pandas.__doc__ = "One period as a DataFrame: t and one column per state."


def _install_iprc():
    run = _nsprc.IprcRun
    run.t = property(lambda self: self.iprc.t, doc="Time since phase zero of each sample, " + _TIME)
    run.z = property(lambda self: _rows(self.iprc.z, self),
                     doc="z at each sample (rows), per state (columns), in the model's time unit "
                         "per unit of the state")
    run.phase = property(lambda self: self.iprc.t / self.cycle.period,
                         doc="Phase of each sample, t / period, in [0, 1]")
    run.event = property(lambda self: self.iprc.event,
                         doc="The event index of the two samples at each event, else -1")
    run.period = _period_property()
    run.__call__ = _iprc_call
    run._fields = ("cycle", "t", "phase", "z", "event", "period")
    run.to_pandas = lambda self: _frame({"t": self.t, "phase": self.phase, "event": self.event},
                                        _state_names(self), self.z)
    run.to_pandas.__doc__ = "The iPRC as a DataFrame: t, phase, event and one column per state."


def _install_bruteforce():
    run = _nsprc.BruteForceRun
    run.period = _period_property()
    run.t = property(lambda self: self.bruteforce.t,
                     doc="Time since phase zero of each phase, " + _TIME)
    run.phase = property(lambda self: self.bruteforce.t / self.cycle.period,
                         doc="Phase of each sample, t / period, in [0, 1)")
    run.z = property(lambda self: _rows(self.bruteforce.z, self),
                     doc="The direct iPRC (phases x states), in the model's time unit per unit "
                         "of the state")
    run.sample_status = property(lambda self: self.bruteforce.sample_status,
                                 doc="Per phase: 'ok', 'unsettled', 'failed', 'not_computed'")
    run.simulations = property(lambda self: self.bruteforce.simulations,
                               doc="Perturbed and reference runs")
    run.threads = property(lambda self: self.bruteforce.threads, doc="Worker threads used")
    run.interrupted = property(lambda self: self.bruteforce.interrupted,
                               doc="Stopped early: the phases not done are NaN")
    run._fields = ("cycle", "period", "t", "phase", "z", "bruteforce")
    run.to_pandas = lambda self: _frame(
        {"t": self.t, "phase": self.phase, "status": self.sample_status}, _state_names(self),
        self.z)
    run.to_pandas.__doc__ = ("The direct iPRC as a DataFrame: t, phase, status and one column "
                             "per state.")

    run = _nsprc.CompareRun
    run.period = _period_property()
    run._fields = ("cycle", "period", "adjoint", "bruteforce", "adjoint_at_phases", "agreement",
                   "worst", "event_window", "phases_compared", "phases_near_events", "times")
    run.to_pandas = _compare_frame


def _compare_frame(self):
    """Both iPRCs at the brute force's phases, as compare.csv: t, then per state NAME_adjoint
    and NAME_bruteforce."""
    pd = _pandas()
    columns = {"t": self.bruteforce.t}
    adjoint, direct = _rows(self.adjoint_at_phases, self), _rows(self.bruteforce.z, self)
    for k, name in enumerate(_state_names(self)):
        columns[name + "_adjoint"] = adjoint[:, k]
        columns[name + "_bruteforce"] = direct[:, k]
    return pd.DataFrame(columns)


def _install_sensitivity():
    run = _nsprc.SensitivityRun
    run.period = _period_property()
    run._fields = ("cycle", "period", "table", "dT_dp", "isrc")
    run.to_pandas = lambda self: _pandas().DataFrame(self.table)
    run.to_pandas.__doc__ = "The dT/dp table as a DataFrame, one row per parameter."


def _install_sweep():
    run = _nsprc.SweepRun
    run._fields = ("parameters", "axes", "point_index", "values", "point_status",
                   "point_message", "period", "multipliers", "max_multiplier",
                   "trivial_multiplier_error", "max_normalization_error", "rhythm",
                   "rhythm_events", "rhythm_period", "observed", "same_rhythm", "reference",
                   "threads", "interrupted")
    run.__len__ = lambda self: len(self.point_status)
    run.to_pandas = _sweep_frame


def _sweep_frame(self):
    """One row per point: its index in the grid, its parameter values, status, message, period, max multiplier,
    max |z . F - 1|, rhythm, rhythm period, same rhythm and observed."""
    pd = _pandas()
    columns = {"index": self.point_index}
    columns.update({name: self.values[:, a] for a, name in enumerate(self.parameters)})
    columns.update({"status": self.point_status, "message": self.point_message,
                    "period": self.period, "max_multiplier": self.max_multiplier,
                    "max_normalization_error": self.max_normalization_error,
                    "rhythm": self.rhythm, "rhythm_period": self.rhythm_period,
                    "same_rhythm": self.same_rhythm, "observed": self.observed})
    return pd.DataFrame(columns)


def _install_coupling():
    run = _nsprc.CouplingRun
    run._fields = ("lags", "instances", "terms", "pairs", "checks", "lag_sensitivities",
                   "pairs_are_network", "network_locks", "network_locks_done",
                   "network_lock_starts", "warning")
    run.to_pandas = _coupling_frame


def _coupling_frame(self):
    """One row per lag: psi, H_TERM per coupling term and drift_SECOND-FIRST per pair, as
    coupling.csv."""
    # An interrupted run's later terms (and pairs) have no values: no column, as in the CSV.
    columns = {"psi": self.lags}
    for name, term in self.terms.items():
        if len(term["h"]) == len(self.lags):
            columns["H_" + name] = term["h"]
    for pair in self.pairs:
        if len(pair["drift"]) == len(self.lags):
            columns["drift_%s-%s" % (pair["second"], pair["first"])] = pair["drift"]
    return _pandas().DataFrame(columns)


def install():
    _nsprc.RunRecord.to_dict = _run_to_dict
    _install_trajectories()
    _install_iprc()
    _install_bruteforce()
    _install_sensitivity()
    _install_sweep()
    _install_coupling()
    _nsprc.BenchRun._fields = ("cycle", "timings")
