// nsprc.coupling's record: each instance's own cycle, H of every coupling term on the lags, the
// drift and locked lags of each coupled pair, and the check on the network.

#include <cmath>

#include "records.h"

namespace nsprc::python {
namespace {

py::list Instances(const NetworkCoupling& c) {
  py::list out;
  for (const InstanceCycle& i : c.instances) {
    py::dict d;
    d["name"] = i.name;
    d["driven"] = i.driven;
    d["status"] = ToString(i.cycle->status);
    d["period"] = i.cycle->period > 0 ? i.cycle->period : std::nan("");
    d["network_period"] = i.network_period > 0 ? i.network_period : std::nan("");
    d["cycle"] = py::cast(*i.cycle);
    d["iprc"] = i.driven && i.cycle->ok() ? py::cast(*i.iprc) : py::object(py::none());
    out.append(d);
  }
  return out;
}

py::dict Terms(const NetworkCoupling& c) {
  py::dict out;
  for (const CouplingTermResult& t : c.terms) {
    py::dict d;
    d["driven"] = c.instances[t.driven].name;
    d["driver"] = c.instances[t.driver].name;
    d["h"] = ToArray(t.h);
    // A term whose H was not reached (an interrupted run) has no errors yet: NaN, not 0.
    d["quadrature_error"] = c.Tabulated(t.h) ? t.quadrature_error : std::nan("");
    d["state_error"] = c.Tabulated(t.h) ? t.state_error : std::nan("");
    d["zero_to_accuracy"] = t.zero_to_accuracy;
    out[py::str(t.name)] = d;
  }
  return out;
}

py::list Locks(const std::vector<LockedLag>& locks) {
  py::list out;
  for (const LockedLag& l : locks) {
    py::dict d;
    d["lag"] = l.lag;
    d["slope"] = l.slope;
    d["stable"] = l.stable();
    out.append(d);
  }
  return out;
}

py::list Pairs(const NetworkCoupling& c) {
  py::list out;
  for (const PairLocking& p : c.pairs) {
    py::dict d;
    d["first"] = c.instances[p.first].name;
    d["second"] = c.instances[p.second].name;
    d["drift"] = ToArray(p.drift);
    d["locks"] = Locks(p.locks);
    out.append(d);
  }
  return out;
}

py::list NetworkLocks(const NetworkCoupling& c) {
  py::list out;
  for (const NetworkLock& l : c.network_locks) {
    py::dict phases;
    for (size_t i = 0; i < c.instances.size(); ++i) {
      phases[c.instances[i].name.c_str()] = l.phases[i];
    }
    py::dict d;
    d["phases"] = phases;
    d["period"] = l.period;
    d["growth"] = l.growth;
    d["stable"] = l.stable();
    out.append(d);
  }
  return out;
}

py::list Checks(const NetworkCoupling& c) {
  py::list out;
  for (const LockCheck& k : c.checks) {
    py::dict d;
    d["configuration"] = k.configuration + 1;  // 1-based, as checks.csv and summary.json
    d["coupling_scale"] = k.coupling_scale;
    d["status"] = k.status;
    d["message"] = k.message;
    d["period"] = k.period;
    d["predicted"] = ToArray(k.predicted);
    d["measured"] = ToArray(k.measured);
    d["error"] = k.error;
    out.append(d);
  }
  return out;
}

py::list LagSensitivities(const HybridModel& model, const NetworkCoupling& c) {
  py::list out;
  for (const LagSensitivity& s : c.lag_sensitivities) {
    py::dict d;
    d["parameter"] = model.spec().parameters[s.parameter].name;
    d["first"] = c.instances[c.pairs[s.pair].first].name;
    d["second"] = c.instances[c.pairs[s.pair].second].name;
    d["configuration"] = s.configuration + 1;  // as in lag_sensitivity.csv: 0 for a pair's own
    d["lag"] = s.lag;
    d["dlag_dp"] = s.dlag_dp;
    d["measured_dlag_dp"] = s.measured_dlag_dp;
    d["status"] = s.status;
    out.append(d);
  }
  return out;
}

}  // namespace

template <>
py::class_<CouplingRun, RunRecord> BindRecord<CouplingRun>(py::module_& m) {
  return RecordClass<CouplingRun>(
             m, "CouplingRun",
             "The result of nsprc.coupling: the phase interaction function H of each coupling "
             "term on the lags psi (in cycles: the driver ahead of the driven instance by psi), "
             "the drift of each coupled pair's relative phase and its zeros (the locked lags)")
      .def_property_readonly(
          "lags", [](const CouplingRun& r) { return ToArray(r.coupling.lags); },
          "psi = i / lags, in cycles")
      .def_property_readonly(
          "instances", [](const CouplingRun& r) { return Instances(r.coupling); },
          "Each instance alone, one dict per instance: name, driven, status, period, "
          "network_period (its period in the locked network as a chain of single drivers sets "
          "it), cycle (nsprc.Cycle) and iprc (nsprc.Iprc, if driven)")
      .def_property_readonly(
          "terms", [](const CouplingRun& r) { return Terms(r.coupling); },
          "{term: {driven, driver, h}}: h is H(psi) on the lags (dimensionless: the driven "
          "instance's average phase advance per unit time; empty if an interrupt came first)")
      .def_property_readonly(
          "pairs", [](const CouplingRun& r) { return Pairs(r.coupling); },
          "One dict per coupled pair: first, second (psi is second's phase minus first's), "
          "drift (d psi/dt times first's period, on the lags) and locks (lag, slope, stable)")
      .def_property_readonly(
          "checks", [](const CouplingRun& r) { return Checks(r.coupling); },
          "With check=True, one dict per configuration and strength: configuration (which "
          "stable configuration, from 1, counting stable locks only, as checks.csv), "
          "coupling_scale, status, message, "
          "period, predicted and measured (per pair, in cycles) and error (the largest "
          "|measured - predicted|)")
      .def_property_readonly(
          "lag_sensitivities",
          [](const CouplingRun& r) { return LagSensitivities(*r.model, r.coupling); },
          "With lag_params, one dict per parameter and stable lag: parameter, first, second, "
          "configuration (the stable configuration it is at, numbered as the checks', from 1; "
          "0 where the pairs are the network), lag, dlag_dp (cycles per unit of the parameter, from H), measured_dlag_dp (with "
          "check=True, on the network at p +- 1%; else NaN) and status")
      .def_property_readonly(
          "pairs_are_network", [](const CouplingRun& r) { return r.coupling.pairs_are_network; },
          "Whether the pairs' lags are the network's locked state (every instance driven by at "
          "most one other, no loop of drivers round three or more)")
      .def_property_readonly(
          "network_locks", [](const CouplingRun& r) { return NetworkLocks(r.coupling); },
          "When the pairs are not the network: its locks from the whole network's phase model "
          "(empty also when an interrupt came before it ended: network_locks_done), "
          "stable and unstable, one dict each: phases ({instance: phase in cycles, the first "
          "coupled one's 0; NaN if uncoupled}), period (the locked network's), growth (the "
          "largest real part of the relative phases' eigenvalues per period: the slowest "
          "relaxation's rate, negative, for a stable lock) and stable")
      .def_property_readonly(
          "network_lock_starts",
          [](const CouplingRun& r) {
            return py::make_tuple(r.coupling.starts_tried, r.coupling.starts_settled);
          },
          "(tried, settled): the starts the whole network's locks were sought from, and how many "
          "relaxed to a stable lock (a lock whose basin holds none of them is missed)")
      .def_readonly("warning", &CouplingRun::warning,
                    "With check: why the predicted lags may not be the network's though every "
                    "check ran (their errors do not shrink with the coupling strength), or ''")
      .def_property_readonly(
          "network_locks_done", [](const CouplingRun& r) { return r.network_locks_done(); },
          "False when an interrupt came before the whole network's phase model ran to its end "
          "(network_locks is then empty for want of it)");
}

}  // namespace nsprc::python
