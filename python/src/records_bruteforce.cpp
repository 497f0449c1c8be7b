// nsprc.bruteforce's and nsprc.compare's records: the direct iPRC, and its agreement with the
// adjoint's.

#include "records.h"

namespace nsprc::python {
namespace {

// The agreement table as the command line prints it, one row per state (fractions of the
// state's max |z|; the command line prints them in percent).
py::list AgreementRows(const HybridModel& model, const IprcAgreement& agreement) {
  py::list rows;
  const ModelSpec& spec = model.spec();
  for (size_t k = 0; k < agreement.components.size(); ++k) {
    const ComponentAgreement& c = agreement.components[k];
    py::dict row;
    row["state"] = spec.states[k].name;
    row["max_abs_z"] = c.max_abs_z;
    row["max_difference"] = c.max_difference;
    row["rms_difference"] = c.rms_difference;
    row["max_difference_all"] = c.max_difference_all;
    rows.append(row);
  }
  return rows;
}

}  // namespace

template <>
py::class_<BruteForceRun, RunRecord> BindRecord<BruteForceRun>(py::module_& m) {
  return RecordClass<BruteForceRun>(m, "BruteForceRun", "The result of nsprc.bruteforce")
      .def_readonly("cycle", &BruteForceRun::cycle, "The limit cycle (nsprc.Cycle)")
      .def_readonly("bruteforce", &BruteForceRun::bruteforce,
                    "The direct iPRC (nsprc.BruteForceIprc; empty without a cycle)");
}

template <>
py::class_<CompareRun, RunRecord> BindRecord<CompareRun>(py::module_& m) {
  return RecordClass<CompareRun>(m, "CompareRun", "The result of nsprc.compare")
      .def_readonly("cycle", &CompareRun::cycle, "The limit cycle (nsprc.Cycle)")
      .def_readonly("adjoint", &CompareRun::adjoint,
                    "The adjoint iPRC on the same phases (nsprc.Iprc), both sides of each event")
      .def_readonly("bruteforce", &CompareRun::bruteforce, "The direct iPRC (nsprc.BruteForceIprc)")
      .def_property_readonly(
          "adjoint_at_phases",
          [](const CompareRun& r) {
            std::vector<Vector> rows;
            if (r.adjoint.ok() && !r.bruteforce.samples.empty()) {
              for (const IprcSample* s : AdjointAtPhases(r.adjoint, r.bruteforce)) rows.push_back(s->z);
            }
            return Rows(rows, r.model->num_states());
          },
          "The adjoint iPRC at the brute force's phases, row for row with bruteforce.z")
      .def_property_readonly(
          "agreement",
          [](const CompareRun& r) { return AgreementRows(*r.model, r.agreement); },
          "Per state, as the command line's table: max_abs_z (adjoint), and the brute force's\n"
          "max_difference and rms_difference away from events and max_difference_all at every\n"
          "phase, each a fraction of the state's max |z| (the command line prints percent)")
      .def_property_readonly("worst", [](const CompareRun& r) { return r.agreement.worst; },
                             "The largest max_difference over the states (a fraction)")
      .def_property_readonly("event_window", [](const CompareRun& r) { return r.agreement.event_window; },
                             "Phases this near an event (time unit) were set apart")
      .def_property_readonly("phases_compared", [](const CompareRun& r) { return r.agreement.phases_compared; },
                             "Phases away from events")
      .def_property_readonly(
          "phases_near_events", [](const CompareRun& r) { return r.agreement.phases_near_events; },
          "Phases within event_window of an event, compared only in max_difference_all")
      .def_property_readonly(
          "times",
          [](const CompareRun& r) {
            py::dict d;
            d["adjoint_seconds"] = r.times.adjoint_seconds;
            d["bruteforce_seconds"] = r.times.bruteforce_seconds;
            d["speedup"] = r.times.speedup;
            return d;
          },
          "Wall-clock time of each method (the adjoint's includes the cycle) and their ratio");
}

}  // namespace nsprc::python
