#include "records.h"

#include "nsprc/sim/trajectory.h"

namespace nsprc::python {

py::array_t<double> ToArray(const Matrix& m) {
  py::array_t<double> out({m.rows(), m.cols()});
  auto view = out.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) view(i, j) = m(i, j);
  }
  return out;
}

py::array_t<double> Rows(const std::vector<Vector>& rows, int columns) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(columns)});
  auto view = out.mutable_unchecked<2>();
  for (size_t i = 0; i < rows.size(); ++i) {
    for (int j = 0; j < columns; ++j) view(i, j) = rows[i][j];
  }
  return out;
}

namespace {

// The events of a trajectory: time, kind, what was crossed, landed on or left, direction.
py::list Events(const HybridModel& model, const Trajectory& trajectory) {
  py::list out;
  const ModelSpec& spec = model.spec();
  for (const Event& e : trajectory.events) {
    py::dict d;
    d["t"] = e.t;
    d["kind"] = ToString(e.kind);
    d["name"] = e.kind == EventKind::kCrossing ? spec.surfaces[e.index].name : spec.walls[e.index].name;
    d["direction"] = e.direction;
    d["x"] = ToArray(e.x);
    out.append(d);
  }
  return out;
}

py::array_t<std::complex<double>> Multipliers(const LimitCycle& c) {
  return py::array_t<std::complex<double>>(c.multipliers.size(), c.multipliers.data());
}

}  // namespace

void BindRecords(py::module_& m) {
  py::class_<RunRecord>(m, "RunRecord", "What every analysis returns: status, report, files")
      .def_readonly("command", &RunRecord::command, "The analysis: 'iprc', 'compare', ...")
      .def_property_readonly("ok", &RunRecord::ok,
                             "Whether the results are right to the requested accuracy")
      .def_property_readonly("status", [](const RunRecord& r) { return r.status.code; },
                             "'ok', or the failure's code (docs/architecture.md lists them)")
      .def_property_readonly("message", [](const RunRecord& r) { return r.status.message; },
                             "What stopped and where, when not ok")
      .def_property_readonly("model", [](const RunRecord& r) { return r.model; },
                             "The model as configured for the run")
      .def_readonly("seconds", &RunRecord::seconds, "Wall-clock time of the whole run")
      .def_property_readonly(
          "files",
          [](const RunRecord& r) {
            std::vector<std::string> files;
            for (const auto& f : r.output.files) files.push_back(f.string());
            return files;
          },
          "The files written (none unless an output folder was given)")
      .def(
          "report", [](const RunRecord& r) { return r.Report(); },
          "The text the command line prints for this run")
      .def("brief", &RunRecord::BriefReport, "One line: the status and the headline numbers")
      .def("__repr__", [](const RunRecord& r) { return "<nsprc " + r.BriefReport() + ">"; });

  py::class_<LimitCycle>(m, "Cycle", "A limit cycle: period, Floquet multipliers, one period")
      .def_property_readonly("ok", &LimitCycle::ok)
      .def_property_readonly("status", [](const LimitCycle& c) { return std::string(ToString(c.status)); })
      .def_readonly("message", &LimitCycle::message)
      .def_readonly("period", &LimitCycle::period)
      .def_property_readonly("x0", [](const LimitCycle& c) { return ToArray(c.x0); },
                             "The state at phase zero")
      .def_property_readonly("multipliers", &Multipliers,
                             "Floquet multipliers by decreasing modulus (complex)")
      .def_property_readonly("monodromy", [](const LimitCycle& c) { return ToArray(c.monodromy); })
      .def_property_readonly(
          "t", [](const LimitCycle& c) { return py::array_t<double>(c.trajectory.times.size(), c.trajectory.times.data()); },
          "Times of the recorded period, from 0 to the period")
      .def_property_readonly(
          "x",
          [](const LimitCycle& c) {
            return Rows(c.trajectory.states, static_cast<int>(c.x0.size()));
          },
          "States of the recorded period, one row per time")
      .def_readonly("trivial_multiplier_error", &LimitCycle::trivial_multiplier_error)
      .def_readonly("closure_residual", &LimitCycle::closure_residual)
      .def_readonly("newton_iterations", &LimitCycle::newton_iterations)
      .def_readonly("transient_periods", &LimitCycle::transient_periods);

  py::class_<Iprc>(m, "Iprc", "An infinitesimal phase response curve z(t) along a cycle")
      .def_property_readonly("ok", &Iprc::ok)
      .def_property_readonly("status", [](const Iprc& z) { return std::string(z.code()); })
      .def_readonly("message", &Iprc::message)
      .def_property_readonly(
          "t",
          [](const Iprc& z) {
            py::array_t<double> t(z.samples.size());
            for (size_t i = 0; i < z.samples.size(); ++i) t.mutable_at(i) = z.samples[i].t;
            return t;
          },
          "Time since phase zero of each sample (an event's time twice: both sides)")
      .def_property_readonly(
          "z",
          [](const Iprc& z) {
            std::vector<Vector> rows;
            for (const auto& s : z.samples) rows.push_back(s.z);
            return Rows(rows, static_cast<int>(z.z0.size()));
          },
          "z at each sample, one row per sample, one column per state (per unit of the state)")
      .def_property_readonly(
          "event",
          [](const Iprc& z) {
            py::array_t<int> e(z.samples.size());
            for (size_t i = 0; i < z.samples.size(); ++i) e.mutable_at(i) = z.samples[i].event;
            return e;
          },
          "For the two samples at each event, its index in the cycle's events; else -1")
      .def_property_readonly("z0", [](const Iprc& z) { return ToArray(z.z0); })
      .def_readonly("max_normalization_error", &Iprc::max_normalization_error)
      .def_readonly("periodicity_error", &Iprc::periodicity_error)
      .def_readonly("seconds", &Iprc::seconds);
}

void BindCycleRun(py::module_& m) {
  py::class_<CycleRun, RunRecord>(m, "CycleRun", "The result of nsprc.cycle")
      .def_readonly("cycle", &CycleRun::cycle)
      .def_property_readonly("events", [](const CycleRun& r) {
        return Events(*r.model, r.cycle.trajectory);
      }, "The cycle's events: t, kind, name, direction, x");
}

void BindIprcRun(py::module_& m) {
  py::class_<IprcRun, RunRecord>(m, "IprcRun", "The result of nsprc.iprc")
      .def_readonly("cycle", &IprcRun::cycle)
      .def_readonly("iprc", &IprcRun::iprc)
      .def_property_readonly("events", [](const IprcRun& r) {
        return Events(*r.model, r.cycle.trajectory);
      }, "The cycle's events: t, kind, name, direction, x");
}

}  // namespace nsprc::python
