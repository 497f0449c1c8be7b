// The model class of `import nsprc`, and nsprc.load.

#include "model.h"

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "nsprc/api/model_catalogue.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "options.h"
#include "records.h"

namespace nsprc::python {
namespace {

std::string SettingText(const std::string& name, py::handle value) {
  const std::string what = "parameter " + QuoteInput(name);
  if (py::isinstance<py::str>(value)) return TextValue(what, value);
  if (IsReal(value)) return FormatNumber(RealValue(what, value));
  throw InputError(what + " must be a number (or a choice's value)");
}

// x as one number per state: a list, a tuple or a 1-D array of reals (not complex numbers, whose
// imaginary part numpy would drop, nor strings).
Vector StateVector(const HybridModel& h, const py::object& x) {
  const int n = h.num_states();
  const std::string expected = "x must be " + CountOf(n, "number") + ", one per state";
  py::array array;
  try {
    array = py::module_::import("numpy").attr("asarray")(x);
  } catch (const py::error_already_set&) {  // a ragged list, say
    throw InputError(expected);
  }
  const char kind = array.dtype().kind();
  if (array.ndim() != 1 || array.size() != n || (kind != 'f' && kind != 'i' && kind != 'u')) {
    throw InputError(expected);
  }
  const auto values = py::array_t<double, py::array::forcecast>::ensure(array);
  Vector v(n);
  for (int i = 0; i < n; ++i) v[i] = values.at(i);
  return v;
}

}  // namespace

std::shared_ptr<HybridModel> Load(const std::string& model, py::object parameter_file,
                                  const py::kwargs& settings) {
  ModelRequest request;
  request.model = TextValue("model", model);
  if (!parameter_file.is_none()) {
    request.parameter_file = TextValue("params", py::str(parameter_file));
  }
  for (auto [key, value] : settings) {
    const std::string name = TextValue("a parameter's name", py::str(key));
    request.settings.emplace_back(name, SettingText(name, value));
  }
  return std::shared_ptr<HybridModel>(LoadModel(request));
}

namespace {

py::list StateList(const HybridModel& m) {
  py::list states;
  const Vector x0 = m.InitialState();
  for (int i = 0; i < m.num_states(); ++i) {
    const StateInfo& s = m.spec().states[i];
    py::dict d;
    d["name"] = s.name;
    d["unit"] = s.unit;
    d["doc"] = s.description;
    d["initial"] = x0[i];
    // Plots show value * display_scale in display_unit (theta in degrees, say).
    d["display_unit"] = s.display_unit.empty() ? s.unit : s.display_unit;
    d["display_scale"] = s.display_scale;
    states.append(d);
  }
  return states;
}

py::list ParameterList(const HybridModel& m) {
  py::list parameters;
  for (int i = 0; i < m.num_parameters(); ++i) {
    const ParameterInfo& p = m.spec().parameters[i];
    py::dict d;
    d["name"] = p.name;
    d["value"] = m.parameters()[i];
    d["default"] = p.value;
    d["unit"] = p.unit;
    d["doc"] = p.description;
    d["domain"] = p.domain == ParameterDomain::kPositive      ? "positive"
                  : p.domain == ParameterDomain::kNonNegative ? "nonnegative"
                                                              : "any";
    parameters.append(d);
  }
  return parameters;
}

py::list ChoiceList(const HybridModel& m) {
  py::list choices;
  for (const ChoiceInfo& c : m.spec().choices) {
    py::dict d;
    d["name"] = c.name;
    d["value"] = m.choice(c.name);
    d["values"] = c.values;
    d["doc"] = c.description;
    choices.append(d);
  }
  return choices;
}

}  // namespace

void BindModel(py::module_& m) {
  py::class_<HybridModel, std::shared_ptr<HybridModel>>(
      m, "Model", "A hybrid model instance: its states, parameters and choices (see nsprc.load)")
      .def_property_readonly("name", &HybridModel::name, "As nsprc.models() lists it, or the file's")
      .def_property_readonly("title", [](const HybridModel& h) { return h.spec().title; },
                             "What the model is, in a line")
      .def_property_readonly("time_unit", [](const HybridModel& h) { return h.spec().time_unit; },
                             "The unit of t and of periods ('ms', or '1' if dimensionless)")
      .def_property_readonly("file", [](const HybridModel& h) { return h.spec().source_file; },
                             "The model file it was read from ('' for a built-in model)")
      .def_property_readonly("states", &StateList,
                             "States, a dict each: name, unit, doc, initial (the initial value), "
                             "and display_unit and display_scale (plots show value * "
                             "display_scale in display_unit: theta in degrees, say)")
      .def_property_readonly("parameters", &ParameterList,
                             "Parameters, a dict each: name, value and default (in unit), unit, "
                             "doc, domain ('positive', 'nonnegative' or 'any')")
      .def_property_readonly("choices", &ChoiceList,
                             "Choices, a dict each: name, value, values (the allowed ones), doc")
      .def_property_readonly(
          "surfaces",
          [](const HybridModel& h) {
            py::list out;
            for (const SurfaceInfo& s : h.spec().surfaces) {
              py::dict d;
              d["name"] = s.name;
              d["kind"] = ToString(s.kind);
              d["doc"] = s.description;
              out.append(d);
            }
            return out;
          },
          "Switching surfaces: name, kind (jump, kink or marker), doc")
      .def_property_readonly(
          "walls",
          [](const HybridModel& h) {
            py::list out;
            for (const WallInfo& w : h.spec().walls) out.append(w.name);
            return out;
          },
          "Hard walls, by name")
      .def_property_readonly(
          "plot_panels",
          [](const HybridModel& h) {
            std::vector<std::vector<std::string>> panels = h.spec().plot_panels;
            if (panels.empty()) {  // as the command line's plots: one panel per state
              for (const StateInfo& s : h.spec().states) panels.push_back({s.name});
            }
            return panels;
          },
          "The states drawn together, panel by panel, as in the command line's plots")
      .def_property_readonly(
          "initial_state", [](const HybridModel& h) { return ToArray(h.InitialState()); },
          "Where simulations and the cycle search start")
      .def(
          "__getitem__",
          [](const HybridModel& h, const std::string& text) -> py::object {
            const std::string name = TextValue("a parameter's name", text);
            if (h.spec().ChoiceIndex(name) >= 0) return py::str(h.choice(name));
            return py::float_(h.parameter(name));
          },
          py::arg("name"), "A parameter's value (a number) or a choice's value (a string), by name")
      .def(
          "__setitem__",
          [](HybridModel& h, const std::string& text, py::object value) {
            const std::string name = TextValue("a parameter's name", text);
            h.SetFromText(name, SettingText(name, value));
          },
          py::arg("name"), py::arg("value"),
          "Sets a parameter (a number) or a choice (one of its values, a string), by name")
      .def(
          "copy", [](const HybridModel& h) { return std::shared_ptr<HybridModel>(h.Clone()); },
          "An independent copy with the same parameter values and choices")
      .def(
          "field",
          [](const HybridModel& h, const py::object& state) {
            const Vector x = StateVector(h, state);
            Vector f(h.num_states());
            h.FreeField(h.DiscreteAt(x), x.data(), f.data());
            return ToArray(f);
          },
          py::arg("x"), "The vector field at x (each surface's side from the sign of g at x)")
      .def(
          "jacobian",
          [](const HybridModel& h, const py::object& state) {
            const Vector x = StateVector(h, state);
            Matrix j(h.num_states(), h.num_states());
            h.FreeJacobian(h.DiscreteAt(x), x.data(), j.data());
            return ToArray(j);
          },
          py::arg("x"), "The exact Jacobian of the field at x")
      .def("__repr__", [](const HybridModel& h) { return "<nsprc.Model '" + h.name() + "'>"; });
}

}  // namespace nsprc::python
