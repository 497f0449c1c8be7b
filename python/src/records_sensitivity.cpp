// nsprc.sensitivity's record: dT/dp per parameter, the iSRC of each one asked for, and the
// finite-difference check.

#include <cmath>
#include <limits>

#include "nsprc/io/sensitivity_output.h"
#include "records.h"

namespace nsprc::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One row per tabulated parameter, the columns of sensitivity.csv (NaN where not computed).
py::list TableRows(const HybridModel& model, const SensitivityAnalysis& analysis) {
  const ModelSpec& spec = model.spec();
  py::list rows;
  for (const PeriodSensitivity& e : analysis.periods.entries) {
    const ParameterInfo& info = spec.parameters[e.parameter];
    py::dict row;
    row["parameter"] = info.name;
    row["value"] = model.parameters()[e.parameter];
    row["unit"] = info.unit;
    row["dT_dp"] = e.dT_dp;
    row["dT_dp_unit"] = PeriodSensitivityUnit(spec, e.parameter);
    row["integral"] = e.integral;
    row["event_terms"] = e.event_terms;
    row["relative_effect"] = e.relative_effect;
    const ShapeResult* shape = analysis.ShapeOf(e.parameter);
    row["forward_dT_dp"] = shape != nullptr && shape->step.ok() ? shape->response.dT_dp : kNaN;
    const ParameterCheck* check = analysis.CheckOf(e.parameter);
    const bool checked = check != nullptr && check->step.ok();
    row["fd_dT_dp"] = checked ? check->fd.dT_dp : kNaN;
    row["fd_relative_difference"] = checked ? check->relative_difference : kNaN;
    // |D(h) - D(h/2)| where the differences at h disagreed and were extrapolated from h/2.
    row["fd_truncation"] = checked && check->fd.extrapolated ? check->fd.dT_dp_truncation : kNaN;
    row["check_status"] = check != nullptr ? py::str(check->step.status) : py::object(py::none());
    rows.append(row);
  }
  return rows;
}

py::dict ShapeCheck(const HybridModel& model, const ShapeAgreement& a) {
  py::dict d;
  d["worst"] = a.worst;
  d["samples_compared"] = a.samples_compared;
  d["samples_near_events"] = a.samples_near_events;
  d["event_window"] = a.event_window;
  py::dict components;
  for (size_t k = 0; k < a.components.size(); ++k) {
    const ShapeComponentAgreement& c = a.components[k];
    py::dict component;
    component["max_abs_gamma1"] = c.max_abs_gamma1;
    component["max_difference"] = c.max_difference;
    component["relative_difference"] = c.relative_difference;
    component["max_truncation"] = c.max_truncation;
    component["relative_truncation"] = c.relative_truncation;
    components[py::str(model.spec().states[k].name)] = component;
  }
  d["components"] = components;
  return d;
}

// Per parameter asked for: its iSRC as arrays, its diagnostics and, with a check, the agreement
// with the finite differences.
py::dict Shapes(const HybridModel& model, const SensitivityAnalysis& analysis) {
  const ModelSpec& spec = model.spec();
  py::dict out;
  for (const ShapeResult& shape : analysis.shapes) {
    const ShapeResponse& r = shape.response;
    py::dict d;
    d["status"] = shape.step.status;
    d["message"] = shape.step.message;
    d["t"] = Column(r.samples, [](const ShapeSample& s) { return s.t; });
    std::vector<Vector> rows;
    for (const ShapeSample& s : r.samples) rows.push_back(s.gamma1);
    d["gamma1"] = Rows(rows, model.num_states());
    d["event"] = Column(r.samples, [](const ShapeSample& s) { return s.event; });
    d["dT_dp"] = shape.step.ok() ? r.dT_dp : kNaN;
    d["forward_relative_difference"] = shape.forward_relative_difference;
    d["forward_resolution"] = shape.forward_resolution;
    d["periodicity_error"] = shape.step.ok() ? r.periodicity_error : kNaN;
    d["phase_condition_error"] = shape.step.ok() ? r.phase_condition_error : kNaN;
    const ParameterCheck* check = analysis.CheckOf(shape.parameter);
    d["check"] = check != nullptr && check->has_shape ? py::object(ShapeCheck(model, check->shape))
                                                       : py::object(py::none());
    out[py::str(spec.parameters[shape.parameter].name)] = d;
  }
  return out;
}

}  // namespace

template <>
py::class_<SensitivityRun, RunRecord> BindRecord<SensitivityRun>(py::module_& m) {
  return RecordClass<SensitivityRun>(m, "SensitivityRun", "The result of nsprc.sensitivity")
      .def_readonly("cycle", &SensitivityRun::cycle, "The limit cycle (nsprc.Cycle)")
      .def_property_readonly(
          "iprc", [](const SensitivityRun& r) -> const Iprc& { return r.analysis.iprc; },
          py::return_value_policy::reference_internal, "The adjoint iPRC the sensitivities use")
      .def_property_readonly(
          "table", [](const SensitivityRun& r) { return TableRows(*r.model, r.analysis); },
          "dT/dp per parameter, one dict per row in the order of the report (by relative effect\n"
          "with all=True): parameter, value, unit, dT_dp, dT_dp_unit, integral, event_terms,\n"
          "relative_effect (p/T dT/dp), forward_dT_dp (from the iSRC), fd_dT_dp and\n"
          "fd_relative_difference (with check=True), fd_truncation (where the differences at h\n"
          "disagreed: |D(h) - D(h/2)|, fd_dT_dp then their extrapolation), check_status; NaN where\n"
          "not computed")
      .def_property_readonly(
          "dT_dp",
          [](const SensitivityRun& r) {
            py::dict d;
            for (const PeriodSensitivity& e : r.analysis.periods.entries) {
              d[py::str(r.model->spec().parameters[e.parameter].name)] = e.dT_dp;
            }
            return d;
          },
          "{parameter: dT/dp}, in the model's time unit per the parameter's unit")
      .def_property_readonly(
          "isrc", [](const SensitivityRun& r) { return Shapes(*r.model, r.analysis); },
          "{parameter: iSRC}: status, message, t, gamma1 (one row per sample, one column per\n"
          "state: the cycle's change per unit of the parameter), event, dT_dp (forward),\n"
          "forward_relative_difference, forward_resolution (what forward and adjoint dT/dp may\n"
          "differ by: near zero it says more than the relative difference), periodicity_error,\n"
          "phase_condition_error, and check\n"
          "(with check=True: worst, per-state relative differences; else None)");
}

}  // namespace nsprc::python
