#include "nsprc/api/internal/run_steps.h"

#include "nsprc/prc/model_cycle.h"

namespace nsprc {

StagedOutput::StagedOutput(const RunContext& context) {
  if (!context.output) return;
  shown_ = context.output->dir;
  folder_ = std::make_unique<StagedFolder>(shown_);
}

WrittenFiles StagedOutput::Commit(const CycleOutput& written) {
  folder_->Commit();
  WrittenFiles out{shown_, {}, written.plot};
  for (const auto& file : written.files) {
    out.files.push_back(shown_ / std::filesystem::relative(file, folder_->staging()));
  }
  return out;
}

LimitCycle FindCycleFor(const HybridModel& model, const CycleOptions& options,
                        const RunContext& context) {
  LimitCycle cycle = FindModelCycle(model, options);
  if (cycle.ok() && context.cycle_found) context.cycle_found(model, cycle);
  return cycle;
}

}  // namespace nsprc
