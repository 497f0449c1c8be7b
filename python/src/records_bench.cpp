// nsprc.bench's record: what was timed on this machine, in one run.

#include "records.h"

namespace nsprc::python {

template <>
py::class_<BenchRun, RunRecord> BindRecord<BenchRun>(py::module_& m) {
  return RecordClass<BenchRun>(m, "BenchRun", "The result of nsprc.bench")
      .def_readonly("cycle", &BenchRun::cycle, "The limit cycle (nsprc.Cycle)")
      .def_property_readonly(
          "timings",
          [](const BenchRun& r) {
            const BenchReport& b = r.bench;
            py::dict d;
            d["hardware_threads"] = b.hardware_threads;
            d["runs"] = b.runs;
            d["period"] = b.period;
            d["one_period_events_seconds"] = b.one_period_events_seconds;
            d["one_period_dense_seconds"] = b.one_period_dense_seconds;
            d["adjoint_seconds"] = b.adjoint_seconds;
            d["adjoint_periods_by_round"] = b.adjoint_periods_by_round;
            d["bruteforce_seconds"] = b.bruteforce_seconds;
            d["bruteforce_threads"] = b.bruteforce_threads;
            d["bruteforce_simulations"] = b.bruteforce_simulations;
            d["ratio"] = b.ratio;
            if (!b.file.empty()) {
              d["file"] = b.file;
              d["file_one_period_events_seconds"] = b.file_one_period_events_seconds;
              d["file_adjoint_seconds"] = b.file_adjoint_seconds;
            }
            return d;
          },
          "Medians of `runs` rounds, seconds: one period (events only, dense output), the\n"
          "analytical iPRC end to end (adjoint_seconds: cycle from the initial state + adjoint),\n"
          "one brute-force run, their ratio; and the model file's, with file=. Each round times\n"
          "one period and then the iPRC; adjoint_periods_by_round: their ratio in each round");
}

}  // namespace nsprc::python
