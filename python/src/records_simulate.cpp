// nsprc.simulate's record: the trajectory, its events and its rhythm.

#include "records.h"

namespace nsprc::python {

template <>
py::class_<SimulateRun, RunRecord> BindRecord<SimulateRun>(py::module_& m) {
  return RecordClass<SimulateRun>(m, "SimulateRun", "The result of nsprc.simulate")
      .def_property_readonly(
          "t", [](const SimulateRun& r) { return ToArray(r.result.trajectory.times); },
          "Times of the recorded steps (N), from 0 to t_end, in the model's time unit")
      .def_property_readonly(
          "x",
          [](const SimulateRun& r) {
            return Rows(r.result.trajectory.states, r.model->num_states());
          },
          "States at those times, one row per time (N x n)")
      .def_property_readonly(
          "events", [](const SimulateRun& r) { return Events(*r.model, r.result.trajectory); },
          "Every event in order: t, kind ('crossing', 'landing', 'liftoff', 'surface_entry', "
          "'surface_exit'), name, direction, x (after a reset; then also x_before)")
      .def_property_readonly("t_end", [](const SimulateRun& r) { return r.result.t_end; },
                             "Where the run stopped: the requested end unless it failed")
      .def_property_readonly(
          "final_state", [](const SimulateRun& r) { return ToArray(r.result.final_state); },
          "The state at t_end")
      .def_property_readonly(
          "phase_times", [](const SimulateRun& r) { return ToArray(r.rhythm.phase_times); },
          "Times of the phase-reference events (phase zero)")
      .def_property_readonly(
          "last_period",
          [](const SimulateRun& r) -> py::object {
            if (r.rhythm.last_period > 0) return py::float_(r.rhythm.last_period);
            return py::none();
          },
          "Time between the last two phase-reference events, or None with fewer than two")
      .def_property_readonly("counters", [](const SimulateRun& r) { return Counters(r.result.counters); },
                             "Integration work: steps, events, evaluations");
}

}  // namespace nsprc::python
