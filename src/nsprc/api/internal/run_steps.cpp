#include "nsprc/api/internal/run_steps.h"

#include "nsprc/prc/model_cycle.h"
#include "nsprc/prc/parallel_for.h"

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
  CycleOptions asked = options;
  asked.simulation.stop_requested = context.interrupt_requested;
  LimitCycle cycle = FindModelCycle(model, asked);
  // An interrupted search stops the run: there is no cycle to write.
  if (context.interrupt_requested && context.interrupt_requested()) throw Interrupted();
  if (cycle.ok() && context.cycle_found) context.cycle_found(model, cycle);
  return cycle;
}

}  // namespace nsprc
