#include "nsprc/api/cycle_run.h"

#include "nsprc/api/report_text.h"
#include "nsprc/api/internal/run_steps.h"
#include "nsprc/io/cycle_output.h"

namespace nsprc {

CycleOptions CycleRunOptions::ToCycleOptions() const {
  ValidateFields(*this);
  CycleOptions options;
  options.simulation.accuracy = accuracy;
  options.Validate();
  return options;
}

CycleRun RunCycle(const HybridModel& model, const CycleRunOptions& options,
                  const RunContext& context) {
  const Stopwatch clock;
  const CycleOptions cycle_options = options.ToCycleOptions();
  auto run = StartRecord<CycleRun>("cycle", model, options);
  StagedOutput stage(context);
  run.cycle = FindCycleFor(model, cycle_options, context);
  if (!run.cycle.ok()) run.status = CycleFailureStatus(run.cycle);
  if (stage.active()) {
    run.output = stage.Commit(WriteCycleOutput(stage.dir(), model, cycle_options, run.cycle,
                                          ProvenanceOf(*context.output, options)));
  }
  run.seconds = clock.Seconds();
  return run;
}

std::string CycleRun::ResultsReport() const { return ""; }  // the cycle is all

std::string CycleRun::BriefReport() const {
  if (!ok()) return model->name() + ": cycle: " + StatusLine(*this);
  return model->name() + ": cycle ok, period " +
         WithUnit(Significant(cycle.period, 9, true), model->spec().time_unit);
}

}  // namespace nsprc
