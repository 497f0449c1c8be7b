// The C++ part of `import nsprc`: models, the analyses of the api layer (one function each, from
// its list in api/analyses.h), their records, and the errors. The Python package (nsprc/) adds
// progress bars, conveniences and docs on top.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "nsprc/api/analyses.h"
#include "nsprc/api/model_catalogue.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "options.h"
#include "records.h"
#include "run_call.h"

namespace nsprc::python {
namespace {

std::string SettingText(const std::string& name, py::handle value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if ((py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)) &&
      !py::isinstance<py::bool_>(value)) {
    return FormatNumber(value.cast<double>());
  }
  throw InputError("parameter " + QuoteInput(name) + " must be a number (or a choice's value)");
}

std::shared_ptr<HybridModel> Load(const std::string& model, py::object parameter_file,
                                  const py::kwargs& settings) {
  ModelRequest request;
  request.model = model;
  if (!parameter_file.is_none()) request.parameter_file = py::str(parameter_file).cast<std::string>();
  for (auto [key, value] : settings) {
    const std::string name = py::str(key).cast<std::string>();
    request.settings.emplace_back(name, SettingText(name, value));
  }
  return std::shared_ptr<HybridModel>(LoadModel(request));
}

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

void BindModel(py::module_& m) {
  py::class_<HybridModel, std::shared_ptr<HybridModel>>(
      m, "Model", "A hybrid model instance: its states, parameters and choices (see nsprc.load)")
      .def_property_readonly("name", &HybridModel::name)
      .def_property_readonly("title", [](const HybridModel& h) { return h.spec().title; })
      .def_property_readonly("time_unit", [](const HybridModel& h) { return h.spec().time_unit; })
      .def_property_readonly("file", [](const HybridModel& h) { return h.spec().source_file; },
                             "The model file it was read from ('' for a built-in model)")
      .def_property_readonly("states", &StateList, "States: name, unit, doc, initial value")
      .def_property_readonly("parameters", &ParameterList,
                             "Parameters: name, value, default, unit, doc, domain")
      .def_property_readonly("choices", &ChoiceList, "Choices: name, value, values, doc")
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
      .def_property_readonly("initial_state", [](const HybridModel& h) { return ToArray(h.InitialState()); })
      .def(
          "__getitem__",
          [](const HybridModel& h, const std::string& name) -> py::object {
            if (h.spec().ChoiceIndex(name) >= 0) return py::str(h.choice(name));
            return py::float_(h.parameter(name));
          },
          "A parameter's value or a choice's value, by name")
      .def(
          "__setitem__",
          [](HybridModel& h, const std::string& name, py::handle value) {
            h.SetFromText(name, SettingText(name, value));
          },
          "Sets a parameter (a number) or a choice (one of its values)")
      .def(
          "copy", [](const HybridModel& h) { return std::shared_ptr<HybridModel>(h.Clone()); },
          "An independent copy with the same parameter values and choices")
      .def(
          "field",
          [](const HybridModel& h, const Vector& x) {
            if (x.size() != h.num_states()) throw InputError("x must have one value per state");
            Vector f(h.num_states());
            h.FreeField(h.DiscreteAt(x), x.data(), f.data());
            return ToArray(f);
          },
          py::arg("x"), "The vector field at x (each surface's side from the sign of g at x)")
      .def(
          "jacobian",
          [](const HybridModel& h, const Vector& x) {
            if (x.size() != h.num_states()) throw InputError("x must have one value per state");
            Matrix j(h.num_states(), h.num_states());
            h.FreeJacobian(h.DiscreteAt(x), x.data(), j.data());
            return ToArray(j);
          },
          py::arg("x"), "The exact Jacobian of the field at x")
      .def("__repr__", [](const HybridModel& h) { return "<nsprc.Model '" + h.name() + "'>"; });
}

// One Python function per analysis of the api's list: f(model, progress=None, **options).
struct AnalysisBinder {
  py::module_& m;
  template <class A>
  void operator()(const A& analysis) {
    using Options = typename A::OptionsType;
    using Run = typename A::RunType;
    BindRecord<Run>(m);
    const auto run = analysis.run;
    const std::string doc = std::string(analysis.description) + ".\n\nOptions:\n" +
                            OptionsDoc<Options>();
    m.def(
        analysis.name,
        [run](const std::shared_ptr<HybridModel>& model, py::object progress,
              const py::kwargs& kwargs) {
          const Options options = OptionsFromKwargs<Options>(kwargs);
          return CallAnalysis(run, *model, options, std::move(progress));
        },
        py::arg("model"), py::arg("progress") = py::none(), doc.c_str());
  }
};

}  // namespace
}  // namespace nsprc::python

PYBIND11_MODULE(_nsprc, m) {
  using namespace nsprc;
  using namespace nsprc::python;
  m.doc() = "nsprc's library: models and analyses (use the nsprc package)";
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<OutputError> output_error(m, "OutputError", PyExc_OSError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const OutputError& e) {
      PyErr_SetString(output_error.ptr(), e.what());
    } catch (const Interrupted&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    }
  });
  BindModel(m);
  BindRecords(m);
  m.def(
      "models",
      [] {
        std::vector<std::string> names;
        for (const CatalogueEntry& e : CatalogueModels()) names.push_back(e.name);
        return names;
      },
      "The built-in models' names");
  m.def("load", &Load, py::arg("model"), py::arg("params") = py::none(),
        "A model by built-in name or model-file path, with a JSON parameter file (params) and\n"
        "parameter or choice values as keywords: load('sns-hip', gfb=0.2, friction='omega')");
  VisitAnalyses(AnalysisBinder{m});
}
