#include "records.h"

#include <variant>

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

py::array_t<double> ToArray(const std::vector<double>& v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

py::array_t<std::complex<double>> ToArray(const std::vector<std::complex<double>>& v) {
  return py::array_t<std::complex<double>>(static_cast<py::ssize_t>(v.size()), v.data());
}

py::array_t<double> Rows(const std::vector<Vector>& rows, int columns) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), static_cast<py::ssize_t>(columns)});
  auto view = out.mutable_unchecked<2>();
  for (size_t i = 0; i < rows.size(); ++i) {
    for (int j = 0; j < columns; ++j) view(i, j) = rows[i][j];
  }
  return out;
}

py::list Events(const HybridModel& model, const Trajectory& trajectory) {
  py::list out;
  const ModelSpec& spec = model.spec();
  for (const Event& e : trajectory.events) {
    py::dict d;
    d["t"] = e.t;
    d["kind"] = ToString(e.kind);
    d["name"] = e.AtSurface() ? spec.surfaces[e.index].name : spec.walls[e.index].name;
    d["direction"] = e.direction;
    d["x"] = ToArray(e.x);
    if (e.IsReset()) d["x_before"] = ToArray(e.x_before);  // x is the state after the reset
    out.append(d);
  }
  return out;
}

py::dict Counters(const SimulationCounters& c) {
  py::dict d;
  d["steps"] = c.steps;
  d["rhs_evaluations"] = c.rhs_evaluations;
  d["jacobian_evaluations"] = c.jacobian_evaluations;
  d["root_evaluations"] = c.root_evaluations;
  d["restarts"] = c.restarts;
  d["events"] = c.events;
  return d;
}

py::dict OptionsDict(const OptionList& options) {
  py::dict d;
  for (const OptionEntry& entry : options) {
    d[py::str(entry.name)] = std::visit(
        [](const auto& value) -> py::object {
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, std::monostate>) {
            return py::none();
          } else {
            return py::cast(value);
          }
        },
        entry.value);
  }
  return d;
}

namespace {

void BindRunRecord(py::module_& m) {
  py::class_<RunRecord>(m, "RunRecord",
                        "What every analysis returns: its status, report, options and files.\n\n"
                        "ok is False for an expected numerical failure (status names it, message "
                        "says what stopped and where); what was computed before it is kept.")
      .def_readonly("command", &RunRecord::command, "The analysis: 'iprc', 'compare', ...")
      .def_property_readonly("ok", &RunRecord::ok,
                             "Whether the results are right to the requested accuracy")
      .def_property_readonly("status", [](const RunRecord& r) { return r.status.code; },
                             "'ok', or the failure's code (docs/architecture.md lists them)")
      .def_property_readonly("message", [](const RunRecord& r) { return r.status.message; },
                             "What stopped and where, when not ok ('' when ok)")
      .def_property_readonly(
          "model",
          [](const RunRecord& r) {
            // A copy at each access: setting a parameter on it must not rewrite the record's
            // inputs next to results computed for the old value.
            return r.model ? std::shared_ptr<HybridModel>(r.model->Clone()) : nullptr;
          },
          "The model as configured for the run (a copy: changing it leaves the record as it is)")
      .def_readonly("seconds", &RunRecord::seconds, "Wall-clock time of the whole run, seconds")
      .def_property_readonly(
          "files",
          [](const RunRecord& r) {
            std::vector<std::string> files;
            for (const auto& f : r.output.files) files.push_back(f.string());
            return files;
          },
          "The files written (none unless out= was given)")
      .def_property_readonly(
          "out",
          [](const RunRecord& r) -> py::object {
            if (!r.output.written()) return py::none();
            return py::str(r.output.dir.string());
          },
          "The folder written, or None")
      .def(
          "report", [](const RunRecord& r) { return r.Report(); },
          "The text the command line prints for this run: the cycle it started from, the\n"
          "results, the status when not ok, the files written")
      .def("brief", &RunRecord::BriefReport, "One line: the status and the headline numbers")
      .def("__repr__", [](const RunRecord& r) { return "<nsprc " + r.BriefReport() + ">"; });
}

void BindCycle(py::module_& m) {
  py::class_<LimitCycle>(m, "Cycle",
                         "A limit cycle: its status, period, Floquet multipliers and one period's "
                         "trajectory from phase zero")
      .def_property_readonly("ok", &LimitCycle::ok, "A stable cycle, closed to the tolerance")
      .def_property_readonly("status", [](const LimitCycle& c) { return std::string(ToString(c.status)); },
                             "'ok' or why not: 'no_oscillation', 'unstable', ...")
      .def_readonly("message", &LimitCycle::message, "Why not ok ('' when ok)")
      .def_readonly("period", &LimitCycle::period, "The period, in the model's time unit")
      .def_property_readonly("x0", [](const LimitCycle& c) { return ToArray(c.x0); },
                             "The state at phase zero")
      .def_property_readonly("multipliers", [](const LimitCycle& c) { return ToArray(c.multipliers); },
                             "Floquet multipliers by decreasing modulus (complex)")
      .def_property_readonly("monodromy", [](const LimitCycle& c) { return ToArray(c.monodromy); },
                             "The monodromy matrix (n x n), saltation matrices included")
      .def_property_readonly("t", [](const LimitCycle& c) { return ToArray(c.trajectory.times); },
                             "Times of the recorded period, from 0 to the period")
      .def_property_readonly(
          "x",
          [](const LimitCycle& c) {
            return Rows(c.trajectory.states, static_cast<int>(c.x0.size()));
          },
          "States of the recorded period, one row per time (N x n)")
      .def_readonly("trivial_multiplier_error", &LimitCycle::trivial_multiplier_error,
                    "|trivial multiplier - 1|")
      .def_readonly("swept_trivial_multiplier_error",
                    &LimitCycle::swept_trivial_multiplier_error,
                    "Where the monodromy was integrated by CVODES (the Magnus sweep along the "
                    "integrator's steps was off), that sweep's |trivial multiplier - 1|; else nan")
      .def_readonly("closure_residual", &LimitCycle::closure_residual,
                    "|x(T) - x(0)|, relative, after Newton shooting")
      .def_readonly("newton_iterations", &LimitCycle::newton_iterations,
                    "Newton shooting steps after the transient")
      .def_readonly("transient_periods", &LimitCycle::transient_periods,
                    "Periods integrated before Newton shooting")
      .def_property_readonly("counters", [](const LimitCycle& c) { return Counters(c.counters); },
                             "Integration work, transient included")
      .def_readonly("seconds", &LimitCycle::seconds, "Wall-clock time of the search, seconds")
      .def("__repr__", [](const LimitCycle& c) {
        return "<nsprc.Cycle " + std::string(ToString(c.status)) + ", period " +
               std::to_string(c.period) + ">";
      });
}

void BindIprc(py::module_& m) {
  py::class_<Iprc>(m, "Iprc",
                   "An infinitesimal phase response curve z(t) along a cycle, by the adjoint "
                   "method: time advance per unit perturbation of each state")
      .def_property_readonly("ok", &Iprc::ok,
                             "The cycle has an iPRC, the sweep completed, z . F = 1 held and z "
                             "came back to z0")
      .def_property_readonly("status", [](const Iprc& z) { return std::string(z.code()); },
                             "'ok', the sweep's failure code, 'not_differentiable', "
                             "'normalization_failed' or 'periodicity_failed'")
      .def_readonly("warning", &Iprc::warning,
                    "Why z may be less accurate than asked (a slowly contracting cycle), or ''")
      .def_readonly("message", &Iprc::message, "Why not ok ('' when ok)")
      .def_property_readonly(
          "t", [](const Iprc& z) { return Column(z.samples, [](const IprcSample& s) { return s.t; }); },
          "Time since phase zero of each sample (an event's time twice: both sides)")
      .def_property_readonly(
          "z",
          [](const Iprc& z) {
            std::vector<Vector> rows;
            for (const auto& s : z.samples) rows.push_back(s.z);
            return Rows(rows, static_cast<int>(z.z0.size()));
          },
          "z at each sample, one row per sample, one column per state (time unit per unit of "
          "the state)")
      .def_property_readonly(
          "event",
          [](const Iprc& z) {
            return Column(z.samples, [](const IprcSample& s) { return s.event; });
          },
          "For the two samples at each event, its index in the cycle's events; else -1")
      .def_property_readonly("z0", [](const Iprc& z) { return ToArray(z.z0); }, "z at phase zero")
      .def_readonly("max_normalization_error", &Iprc::max_normalization_error,
                    "max |z . F - 1| over the samples")
      .def_readonly("periodicity_error", &Iprc::periodicity_error,
                    "|z(0) after one backward sweep - z0| / |z0|")
      .def_readonly("eigenvector_error", &Iprc::eigenvector_error,
                    "A bound on z0's uncertainty: the monodromy's error over 1 - |mu| of its "
                    "largest non-trivial multiplier (reached near a bifurcation)")
      .def_readonly("max_sliding_constraint", &Iprc::max_sliding_constraint,
                    "max |z . d| / (|z| |d|) on segments sliding along a switching surface "
                    "(d = F+ - F-; 0 if none)")
      .def_readonly("seconds", &Iprc::seconds, "Wall-clock time of the adjoint sweep, seconds")
      .def("__repr__", [](const Iprc& z) {
        std::string text = "<nsprc.Iprc ";
        text += z.code();
        text += ", " + std::to_string(z.samples.size()) + " samples>";
        return text;
      });
}

void BindBruteForceIprc(py::module_& m) {
  py::class_<BruteForceIprc>(m, "BruteForceIprc",
                             "The direct iPRC: at each phase, each state perturbed by eps, the "
                             "settled phase shift divided by eps")
      .def_property_readonly("status", [](const BruteForceIprc& b) { return std::string(b.StatusCode()); },
                             "'ok', 'perturbed_runs_failed' or 'interrupted'")
      .def_property_readonly(
          "t",
          [](const BruteForceIprc& b) {
            return Column(b.samples, [](const BruteForceSample& s) { return s.t; });
          },
          "Time since phase zero of each phase, j T / N")
      .def_property_readonly(
          "z",
          [](const BruteForceIprc& b) {
            std::vector<Vector> rows;
            for (const auto& s : b.samples) rows.push_back(s.z);
            return Rows(rows, static_cast<int>(b.eps.size()));
          },
          "The direct iPRC, one row per phase, one column per state (NaN where a run stopped or "
          "the phase was not computed)")
      .def_property_readonly(
          "sample_status",
          [](const BruteForceIprc& b) {
            return Strings(b.samples, [](const BruteForceSample& s) { return s.StatusCode(); });
          },
          "Per phase: 'ok', 'unsettled', 'failed' or 'not_computed'")
      .def_property_readonly(
          "side",
          [](const BruteForceIprc& b) {
            const auto n = static_cast<py::ssize_t>(b.eps.size());
            py::array_t<int> out({static_cast<py::ssize_t>(b.samples.size()), n});
            auto view = out.mutable_unchecked<2>();
            for (size_t j = 0; j < b.samples.size(); ++j) {
              for (py::ssize_t i = 0; i < n; ++i) view(j, i) = b.samples[j].side[i];
            }
            return out;
          },
          "Per phase and state: +1 forward, -1 backward (a wall forbids the other side), 0 "
          "central")
      .def_property_readonly(
          "settled",
          [](const BruteForceIprc& b) {
            const auto n = static_cast<py::ssize_t>(b.eps.size());
            py::array_t<bool> out({static_cast<py::ssize_t>(b.samples.size()), n});
            auto view = out.mutable_unchecked<2>();
            for (size_t j = 0; j < b.samples.size(); ++j) {
              for (py::ssize_t i = 0; i < n; ++i) view(j, i) = b.samples[j].settled[i];
            }
            return out;
          },
          "Per phase and state: whether the phase shift settled within the settle periods")
      .def_property_readonly("eps", [](const BruteForceIprc& b) { return ToArray(b.eps); },
                             "The perturbation of each state")
      .def_readonly("simulations", &BruteForceIprc::simulations, "Perturbed and reference runs")
      .def_readonly("periods_integrated", &BruteForceIprc::periods_integrated,
                    "Model time of every run, in periods (each stops once its shift has settled)")
      .def_readonly("threads", &BruteForceIprc::threads, "Worker threads used")
      .def_readonly("interrupted", &BruteForceIprc::interrupted,
                    "Stopped early: the phases not done are NaN")
      .def_readonly("phases_done", &BruteForceIprc::phases_done, "Phases computed")
      .def_readonly("unsettled", &BruteForceIprc::unsettled,
                    "Samples (phase x state) whose shift had not settled (still reported)")
      .def_readonly("failed", &BruteForceIprc::failed,
                    "Runs that stopped, perturbed or unperturbed (their samples are NaN)")
      .def_readonly("unperturbed_failed", &BruteForceIprc::unperturbed_failed,
                    "Of those, unperturbed runs (each makes its whole phase NaN)")
      .def_readonly("first_failure", &BruteForceIprc::first_failure,
                    "What stopped the first failed run, by phase ('' if none)")
      .def_property_readonly("counters", [](const BruteForceIprc& b) { return Counters(b.counters); },
                             "Integration work of every run")
      .def_readonly("seconds", &BruteForceIprc::seconds, "Wall-clock time, seconds")
      .def("__repr__", [](const BruteForceIprc& b) {
        std::string text = "<nsprc.BruteForceIprc ";
        text += b.StatusCode();
        text += ", " + std::to_string(b.samples.size()) + " phases>";
        return text;
      });
}

}  // namespace

void BindRecords(py::module_& m) {
  BindRunRecord(m);
  BindCycle(m);
  BindIprc(m);
  BindBruteForceIprc(m);
}

}  // namespace nsprc::python
