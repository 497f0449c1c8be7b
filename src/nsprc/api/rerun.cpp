#include "nsprc/api/rerun.h"

#include "nsprc/api/analyses.h"
#include "nsprc/api/internal/recorded_model.h"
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
  const std::unique_ptr<HybridModel> model = LoadRecordedModel(inputs, source);
  std::unique_ptr<RunRecord> record;
  std::string known;
  VisitAnalyses([&](const auto& analysis) {
    if (!analysis.repeatable) return;
    known += (known.empty() ? "" : ", ") + std::string(analysis.name);
    if (record || inputs.result != analysis.name) return;
    typename std::decay_t<decltype(analysis)>::OptionsType options;
    ApplyOptions(inputs.options, source, options);
    try {  // a hand-edited value is the summary's mistake: name it
      ValidateFields(options);
    } catch (const InputError& e) {
      throw InputError(source + ": " + e.what());
    }
    record = std::make_unique<typename std::decay_t<decltype(analysis)>::RunType>(
        analysis.run(*model, options, context));
  });
  if (!record) {
    throw InputError(source + ": cannot repeat a " + QuoteInput(inputs.result) +
                     " result (known: " + known + ")");
  }
  return record;
}

}  // namespace nsprc
