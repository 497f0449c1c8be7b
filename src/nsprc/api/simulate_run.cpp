#include "nsprc/api/simulate_run.h"

#include <sstream>

#include "nsprc/api/report_text.h"
#include "nsprc/api/internal/run_steps.h"
#include "nsprc/io/simulation_output.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

constexpr double kMaxRunsPerSimulation = 1000;

}  // namespace

SimulateRun RunSimulate(const HybridModel& model, const SimulateRunOptions& options,
                        const RunContext& context) {
  const Stopwatch clock;
  ValidateFields(options);
  SimulationOptions simulation;
  simulation.accuracy = options.accuracy;
  simulation.Validate();
  simulation.stop_requested = context.interrupt_requested;
  const double t_end = options.t_end.value_or(model.spec().default_t_end);
  // The integrator's smallest step is a fixed fraction of the horizon (Accuracy::MinStep): far
  // beyond the model's own run time it grows coarser than its events need.
  const double longest = kMaxRunsPerSimulation * model.spec().default_t_end;
  if (t_end > longest) {
    throw InputError(OptionName("t_end") + " = " + FormatNumber(t_end) + " is beyond " +
                     FormatNumber(kMaxRunsPerSimulation) + " times " + model.name() +
                     "'s run time (" + WithUnit(FormatNumber(longest), model.spec().time_unit) +
                     "): simulate in pieces, from the state where the last piece ended");
  }
  auto run = StartRecord<SimulateRun>("simulate", model, options);
  StagedOutput stage(context);
  run.result = Simulate(model, model.InitialState(), 0.0, t_end, simulation);
  run.rhythm = SummarizeRhythm(model.spec(), run.result.trajectory);
  if (!run.result.ok()) {
    run.status = {ToString(run.result.status), "simulation stopped early (" +
                                                   std::string(ToString(run.result.status)) +
                                                   "): " + run.result.message};
  }
  if (stage.active()) {
    const SimulationOutput written =
        WriteSimulationOutput(stage.dir(), model, simulation, run.result,
                              ProvenanceOf(*context.output, options));
    run.output = stage.Commit({written.files, written.plot});
  }
  run.seconds = clock.Seconds();
  return run;
}

std::string SimulateRun::ResultsReport() const {
  std::ostringstream out;
  const std::string& unit = model->spec().time_unit;
  out << model->name() << ": simulated 0 to " << result.t_end << UnitSuffix(unit) << " in "
      << result.seconds * 1e3 << " ms (" << result.counters.steps << " steps, "
      << result.counters.events << " events)\n";
  if (rhythm.last_period > 0) {
    out.precision(9);
    out << "  period between the last two phase-reference events: " << rhythm.last_period
        << UnitSuffix(unit) << "\n";
  }
  return out.str();
}

std::string SimulateRun::BriefReport() const {
  if (!ok()) return model->name() + ": simulate: " + StatusLine(*this);
  return model->name() + ": simulated to " +
         WithUnit(Significant(result.t_end, 6), model->spec().time_unit) + ", " +
         std::to_string(result.counters.events) + " events";
}

}  // namespace nsprc
