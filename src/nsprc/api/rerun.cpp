#include "nsprc/api/rerun.h"

#include "nsprc/api/analyses.h"
#include "nsprc/api/model_catalogue.h"
#include "nsprc/io/run_summary.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {

std::unique_ptr<RunRecord> Rerun(const std::filesystem::path& summary, const RunContext& context) {
  const RunInputs inputs = ReadRunInputs(summary);
  // Built in steps: GCC 12 warns (-Wrestrict, a false positive) on "'" + path + "'".
  std::string source = "'";
  source += summary.string();
  source += "'";
  // Through the catalogue's one path, as --set would give them (FormatNumber reads back exactly).
  ModelRequest request{inputs.model, "", {}};
  for (const auto& [name, value] : inputs.parameters) {
    request.settings.emplace_back(name, FormatNumber(value));
  }
  for (const auto& [name, value] : inputs.choices) request.settings.emplace_back(name, value);
  std::unique_ptr<HybridModel> model;
  try {
    model = LoadModel(request);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  std::unique_ptr<RunRecord> record;
  std::string known;
  VisitAnalyses([&](const auto& analysis) {
    if (!analysis.repeatable) return;
    known += (known.empty() ? "" : ", ") + std::string(analysis.name);
    if (record || inputs.result != analysis.name) return;
    typename std::decay_t<decltype(analysis)>::OptionsType options;
    ApplyOptions(inputs.options, source, options);
    record = std::make_unique<typename std::decay_t<decltype(analysis)>::RunType>(
        analysis.run(*model, options, context));
  });
  if (!record) {
    throw InputError(source + ": cannot repeat a '" + inputs.result + "' result (known: " +
                     known + ")");
  }
  return record;
}

}  // namespace nsprc
