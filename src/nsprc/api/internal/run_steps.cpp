#include "nsprc/api/internal/run_steps.h"

namespace nsprc {

WrittenFiles Written(const OutputTarget& target, const CycleOutput& output) {
  return {target.dir, output.files, output.plot};
}

LimitCycle FindCycleFor(const HybridModel& model, const CycleOptions& options,
                        const RunContext& context) {
  LimitCycle cycle = FindLimitCycle(model, model.InitialState(), options);
  if (cycle.ok() && context.cycle_found) context.cycle_found(model, cycle);
  return cycle;
}

}  // namespace nsprc
