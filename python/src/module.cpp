// The C++ part of `import nsprc`: models, the analyses of the api layer (one function each, from
// its list in api/analyses.h), their records, and the errors. The Python package (nsprc/) adds
// signatures, docs, progress bars and conveniences on top.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

#include "model.h"
#include "nsprc/api/analyses.h"
#include "nsprc/api/model_catalogue.h"
#include "nsprc/api/sweep_merge.h"
#include "nsprc/io/provenance.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/version.h"
#include "options.h"
#include "records.h"
#include "run_call.h"

namespace nsprc::python {
namespace {

// One function per analysis of the api's list, f(model, progress, out, command, **options), and
// its description in `analyses`: name, description, progress unit, default model, its record's
// class name, fields.
struct AnalysisBinder {
  py::module_& m;
  py::list& analyses;
  template <class A>
  void operator()(const A& analysis) {
    using Options = typename A::OptionsType;
    using Run = typename A::RunType;
    const py::class_<Run, RunRecord> record = BindRecord<Run>(m);
    const FieldLister fields = ListFields<Options>();
    const std::string description = fields.PythonWords(analysis.description);
    const auto run = analysis.run;
    m.def(
        analysis.name,
        [run](const std::shared_ptr<HybridModel>& model, py::object progress, py::object out,
              const std::string& command, const py::kwargs& kwargs) {
          const Options options = OptionsFromKwargs<Options>(kwargs);
          std::optional<OutputTarget> output;
          if (!out.is_none()) {
            output = OutputTarget{TextValue("out", py::str(out)), MakeProvenance(command)};
          }
          // On a copy: the run goes on without the interpreter lock, while Python code may
          // change the model it was given.
          const std::unique_ptr<HybridModel> own = model->Clone();
          return CallAnalysis(run, *own, options, std::move(progress), std::move(output));
        },
        py::arg("model"), py::arg("progress"), py::arg("out"), py::arg("command"),
        description.c_str());
    py::dict d;
    d["name"] = analysis.name;
    d["description"] = description;
    d["progress_unit"] = analysis.progress_unit ? py::object(py::str(analysis.progress_unit))
                                                : py::object(py::none());
    d["default_model"] = analysis.default_model ? py::object(py::str(analysis.default_model))
                                                : py::object(py::none());
    d["record"] = record.attr("__name__");
    d["fields"] = fields.Fields();
    analyses.append(d);
  }
};

// A run that breaks an invariant, as a bug of the library would: what the tests of that path call
// (_internal_error_for_tests), since no input reaches one.
CycleRun BrokenInvariantRun(const HybridModel&, const CycleRunOptions&, const RunContext&) {
  throw std::logic_error("a broken invariant, raised on purpose by _internal_error_for_tests");
}

}  // namespace
}  // namespace nsprc::python

PYBIND11_MODULE(_nsprc, m) {
  using namespace nsprc;
  using namespace nsprc::python;
  m.doc() = "nsprc's library: models and analyses (use the nsprc package)";
  m.attr("__version__") = std::string(kVersion);
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<OutputError> output_error(m, "OutputError", PyExc_OSError);
  input_error.attr("__doc__") =
      "Bad input: an unknown model, parameter, choice or option, a malformed file, a value "
      "outside its bounds. Raised before anything is computed or written; the message names "
      "the input.";
  output_error.attr("__doc__") =
      "The system refused a write (a full disk, say): the message names the file and the "
      "reason; the folder is left as it was.";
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
  m.def(
      "sweep_axis",
      [](const std::string& name, const std::vector<double>& values) {
        return SweepAxis::Listed(name, values).Text();
      },
      py::arg("name"), py::arg("values"),
      "A swept parameter with explicit values, as the sweep's params text (NAME=V1,V2,...)");
  m.def("per_unit", &PerUnit, py::arg("numerator"), py::arg("denominator"),
        "A unit per another, as the plots label them: per_unit('ms', 'deg') == 'ms/deg'");
  m.def(
      "_internal_error_for_tests",
      [](const std::shared_ptr<HybridModel>& model) {
        return CallAnalysis(&BrokenInvariantRun, *model, CycleRunOptions{}, py::none(),
                            std::nullopt);
      },
      py::arg("model"),
      "Not part of the API: runs an analysis that throws std::logic_error on its worker thread, "
      "so that the tests see what a bug of the library raises (RuntimeError)");
  py::list analyses;
  VisitAnalyses(AnalysisBinder{m, analyses});
  m.attr("analyses") = analyses;
  // After the analyses: its record's class is bound with the sweep's.
  m.def(
      "sweep_merge",
      [](const std::vector<std::string>& shards, py::object progress, py::object out,
         const std::string& command) {
        std::vector<std::filesystem::path> folders;
        for (const std::string& shard : shards) folders.emplace_back(TextValue("shards", shard));
        std::optional<OutputTarget> output;
        if (!out.is_none()) {
          output = OutputTarget{TextValue("out", py::str(out)), MakeProvenance(command)};
        }
        return CallWithContext<SweepRun>(
            [&](const RunContext& context) { return MergeSweepShards(folders, context); },
            std::move(progress), std::move(output));
      },
      py::arg("shards"), py::arg("progress"), py::arg("out"), py::arg("command"),
      "The folders of a sweep's shards joined into the sweep (use nsprc.sweep_merge)");
}
