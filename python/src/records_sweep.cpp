// nsprc.sweep's record: per grid point the parameter values, the status and what was computed,
// as arrays in grid order (the last parameter varying fastest).

#include <cmath>
#include <limits>

#include "records.h"

namespace nsprc::python {
namespace {

const char* MatchText(RhythmMatch match) {
  switch (match) {
    case RhythmMatch::kSame:
      return "same";
    case RhythmMatch::kDifferent:
      return "different";
    case RhythmMatch::kUnknown:
      break;
  }
  return "unknown";
}

py::array_t<double> PointValues(const ParameterSweep& sweep) {
  const auto axes = static_cast<py::ssize_t>(sweep.axes.size());
  py::array_t<double> out({static_cast<py::ssize_t>(sweep.points.size()), axes});
  auto view = out.mutable_unchecked<2>();
  for (size_t j = 0; j < sweep.points.size(); ++j) {
    for (py::ssize_t a = 0; a < axes; ++a) view(j, a) = sweep.points[j].values[a];
  }
  return out;
}

// One row per point, one column per multiplier (NaN where a point has none).
py::array_t<std::complex<double>> Multipliers(const ParameterSweep& sweep, int n) {
  const std::complex<double> none(std::numeric_limits<double>::quiet_NaN(), 0.0);
  py::array_t<std::complex<double>> out({static_cast<py::ssize_t>(sweep.points.size()),
                                         static_cast<py::ssize_t>(n)});
  auto view = out.mutable_unchecked<2>();
  for (size_t j = 0; j < sweep.points.size(); ++j) {
    const auto& mu = sweep.points[j].multipliers;
    for (int i = 0; i < n; ++i) view(j, i) = i < static_cast<int>(mu.size()) ? mu[i] : none;
  }
  return out;
}

py::dict Reference(const ParameterSweep& sweep) {
  const SweepReference& r = sweep.reference;
  py::dict d;
  d["status"] = ToString(r.status);
  d["message"] = r.message;
  d["period"] = r.status == CycleStatus::kOk ? r.period : std::nan("");
  d["rhythm"] = r.rhythm;
  d["events"] = r.events;
  d["point"] = r.point >= 0 ? py::object(py::int_(r.point)) : py::object(py::none());
  return d;
}

}  // namespace

template <>
py::class_<SweepRun, RunRecord> BindRecord<SweepRun>(py::module_& m) {
  using P = SweepPoint;
  return RecordClass<SweepRun>(
             m, "SweepRun",
             "The result of nsprc.sweep: one entry per grid point in each array, in grid order "
             "(the last parameter varies fastest). A point without a stable cycle is a result "
             "(its status says why), not a failure of the sweep.")
      .def_property_readonly(
          "parameters",
          [](const SweepRun& r) {
            std::vector<std::string> names;
            for (const SweepAxis& a : r.sweep.axes) names.push_back(a.name);
            return names;
          },
          "The swept parameters' names, in axis order")
      .def_property_readonly(
          "axes",
          [](const SweepRun& r) {
            py::dict d;
            for (const SweepAxis& a : r.sweep.axes) d[py::str(a.name)] = ToArray(a.Values());
            return d;
          },
          "{parameter: its values along the axis}")
      .def_property_readonly(
          "point_index",
          [](const SweepRun& r) { return Column(r.sweep.points, [](const P& p) { return p.index; }); },
          "Per point: its index in the grid, from 0 in grid order (of a shard k of n, every n-th "
          "from k - 1)")
      .def_property_readonly("values", [](const SweepRun& r) { return PointValues(r.sweep); },
                             "Each point's parameter values, one row per point, one column per axis")
      .def_property_readonly(
          "point_status",
          [](const SweepRun& r) { return Strings(r.sweep.points, [](const P& p) { return ToString(p.status); }); },
          "Per point: 'ok', the cycle's failure ('no_oscillation', 'unstable', ...),\n"
          "'adjoint_failed' or 'interrupted' (not computed)")
      .def_property_readonly(
          "point_message",
          [](const SweepRun& r) { return Strings(r.sweep.points, [](const P& p) { return p.message; }); },
          "Per point: why it is not ok ('' when ok)")
      .def_property_readonly(
          "period", [](const SweepRun& r) { return Column(r.sweep.points, [](const P& p) { return p.period; }); },
          "Per point: the cycle's period (NaN where the search got no period)")
      .def_property_readonly(
          "multipliers",
          [](const SweepRun& r) { return Multipliers(r.sweep, r.model->num_states()); },
          "Per point: the Floquet multipliers by decreasing modulus (points x n, NaN if none)")
      .def_property_readonly(
          "max_multiplier",
          [](const SweepRun& r) { return Column(r.sweep.points, [](const P& p) { return p.max_multiplier; }); },
          "Per point: the largest modulus besides the trivial multiplier (NaN if none)")
      .def_property_readonly(
          "trivial_multiplier_error",
          [](const SweepRun& r) {
            return Column(r.sweep.points, [](const P& p) { return p.trivial_multiplier_error; });
          },
          "Per point: |trivial multiplier - 1| (NaN without multipliers)")
      .def_property_readonly(
          "max_normalization_error",
          [](const SweepRun& r) {
            return Column(r.sweep.points, [](const P& p) { return p.max_normalization_error; });
          },
          "Per point: max |z . F - 1| of its iPRC (NaN without one)")
      .def_property_readonly(
          "rhythm",
          [](const SweepRun& r) { return Strings(r.sweep.points, [](const P& p) { return p.rhythm; }); },
          "Per point: the rhythm's signature, the events that shape it in order ('' if none)")
      .def_property_readonly(
          "rhythm_events",
          [](const SweepRun& r) { return Strings(r.sweep.points, [](const P& p) { return p.events; }); },
          "Per point: all the rhythm's events in order")
      .def_property_readonly(
          "rhythm_period",
          [](const SweepRun& r) { return Column(r.sweep.points, [](const P& p) { return p.rhythm_period; }); },
          "Per point: the period, or the repeat time of a rhythm observed in a simulation")
      .def_property_readonly(
          "observed",
          [](const SweepRun& r) { return Column(r.sweep.points, [](const P& p) { return p.observed; }); },
          "Per point: its rhythm was observed in a simulation (no phase-reference event)")
      .def_property_readonly(
          "same_rhythm",
          [](const SweepRun& r) {
            return Strings(r.sweep.points, [](const P& p) { return MatchText(p.same_rhythm); });
          },
          "Per point: 'same', 'different' or 'unknown', against the reference's rhythm")
      .def_property_readonly(
          "point_seconds",
          [](const SweepRun& r) { return Column(r.sweep.points, [](const P& p) { return p.seconds; }); },
          "Per point: wall-clock seconds")
      .def(
          "iprc",
          [](const SweepRun& r, int j) -> const Iprc* {
            if (j < 0) j += static_cast<int>(r.sweep.points.size());
            if (j < 0 || j >= static_cast<int>(r.sweep.points.size())) {
              throw py::index_error("no point " + std::to_string(j));
            }
            const auto& iprc = r.sweep.points[j].iprc;
            return iprc ? &*iprc : nullptr;
          },
          py::arg("point"), py::return_value_policy::reference_internal,
          "The iPRC of point `point` (nsprc.Iprc), or None if it has none (nor has any point\n"
          "of a sweep merged from shards: their iPRCs are the folders' files)")
      .def_property_readonly("reference", [](const SweepRun& r) { return Reference(r.sweep); },
                             "What 'same rhythm' compares with: the cycle at the model's values "
                             "without the sweep, or (point) the first ok point")
      .def_property_readonly("threads", [](const SweepRun& r) { return r.sweep.threads; },
                             "Worker threads used")
      .def_property_readonly("interrupted", [](const SweepRun& r) { return r.sweep.interrupted; },
                             "Stopped early: the points not reached say 'interrupted'")
      .def_property_readonly("counters", [](const SweepRun& r) { return Counters(r.sweep.counters); },
                             "Integration work of every point");
}

}  // namespace nsprc::python
