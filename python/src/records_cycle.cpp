// nsprc.cycle's and nsprc.iprc's records: the limit cycle, and the adjoint iPRC along it.

#include "records.h"

namespace nsprc::python {

template <>
py::class_<CycleRun, RunRecord> BindRecord<CycleRun>(py::module_& m) {
  return RecordClass<CycleRun>(m, "CycleRun", "The result of nsprc.cycle")
      .def_readonly("cycle", &CycleRun::cycle, "The limit cycle (nsprc.Cycle)")
      .def_property_readonly(
          "events", [](const CycleRun& r) { return Events(*r.model, r.cycle.trajectory); },
          "The cycle's events over one period: t, kind, name, direction, x (after a reset; then "
          "also x_before)");
}

template <>
py::class_<IprcRun, RunRecord> BindRecord<IprcRun>(py::module_& m) {
  return RecordClass<IprcRun>(m, "IprcRun", "The result of nsprc.iprc")
      .def_readonly("cycle", &IprcRun::cycle, "The limit cycle (nsprc.Cycle)")
      .def_readonly("iprc", &IprcRun::iprc, "The adjoint iPRC (nsprc.Iprc; empty without a cycle)")
      .def_property_readonly(
          "events", [](const IprcRun& r) { return Events(*r.model, r.cycle.trajectory); },
          "The cycle's events over one period: t, kind, name, direction, x (after a reset; then "
          "also x_before)");
}

}  // namespace nsprc::python
