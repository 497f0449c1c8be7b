#include "nsprc/api/bruteforce_run.h"

#include <algorithm>
#include <sstream>

#include "nsprc/api/cycle_run.h"
#include "nsprc/api/report_text.h"
#include "nsprc/api/internal/run_steps.h"
#include "nsprc/io/bruteforce_output.h"
#include "nsprc/io/cycle_output.h"
#include "nsprc/model/format.h"

namespace nsprc {

BruteForceOptions BruteForceRunOptions::ToBruteForceOptions() const {
  ValidateFields(*this);
  BruteForceOptions options = bruteforce;
  options.simulation.accuracy = accuracy;
  options.Validate();
  return options;
}

RunStatus BruteForceRunStatus(const BruteForceIprc& bruteforce) {
  if (bruteforce.interrupted) {
    return {bruteforce.StatusCode(), "interrupted after " + std::to_string(bruteforce.phases_done) +
                                         " of " + std::to_string(bruteforce.samples.size()) +
                                         " phases (the others are nan)"};
  }
  if (bruteforce.failed == 0) return {};
  return {bruteforce.StatusCode(), bruteforce.FailedRuns() +
                                       " (nan in bruteforce.csv); the first: " +
                                       bruteforce.first_failure};
}

BruteForceRun RunBruteForce(const HybridModel& model, const BruteForceRunOptions& options,
                            const RunContext& context) {
  const Stopwatch clock;
  const CycleOptions cycle_options = CycleRunOptions{options.accuracy}.ToCycleOptions();
  const BruteForceOptions bruteforce_options = options.ToBruteForceOptions();
  auto run = StartRecord<BruteForceRun>("bruteforce", model, options);
  StagedOutput stage(context);
  if (FindCycleOrStop(run, stage, cycle_options, options, context)) {
    run.bruteforce =
        ComputeBruteForceIprc(model, run.cycle, bruteforce_options, context.progress);
    run.status = BruteForceRunStatus(run.bruteforce);
    if (stage.active()) {
      run.output = stage.Commit(WriteBruteForceOutput(stage.dir(), model, bruteforce_options,
                                                 run.cycle, run.bruteforce,
                                                 ProvenanceOf(*context.output, options)));
    }
  }
  run.seconds = clock.Seconds();
  return run;
}

std::string BruteForceReport(const HybridModel& model, const BruteForceOptions& options,
                             const BruteForceIprc& bruteforce) {
  std::ostringstream out;
  out << model.name() << ": brute-force iPRC at " << options.phases << " phases in "
      << SecondsText(bruteforce.seconds) << " (" << bruteforce.simulations << " simulations of "
      << Significant(bruteforce.periods_integrated / std::max(1, bruteforce.simulations), 3)
      << " periods on average, on " << bruteforce.threads
      << (bruteforce.threads == 1 ? " thread" : " threads")
      << "; eps = " << FormatNumber(options.eps_rel) << " x mean |x_i|, "
      << (options.central ? "central" : "one-sided") << ")\n";
  if (bruteforce.unsettled > 0) {
    out << "  note: " << bruteforce.unsettled << " samples had not settled within "
        << options.settle_periods << " periods (reported as they were)\n";
  }
  return out.str();
}

std::string BruteForceRun::ResultsReport() const {
  return cycle.ok() ? BruteForceReport(*model, options.bruteforce, bruteforce) : "";
}

std::string BruteForceRun::BriefReport() const {
  if (!ok()) return model->name() + ": bruteforce: " + StatusLine(*this);
  return model->name() + ": brute-force iPRC ok at " +
         std::to_string(options.bruteforce.phases) + " phases in " +
         SecondsText(bruteforce.seconds);
}

}  // namespace nsprc
