#include "nsprc/api/iprc_run.h"

#include <sstream>

#include "nsprc/api/cycle_run.h"
#include "nsprc/api/report_text.h"
#include "nsprc/api/internal/run_steps.h"
#include "nsprc/io/cycle_output.h"
#include "nsprc/io/iprc_output.h"

namespace nsprc {

IprcRun RunIprc(const HybridModel& model, const IprcRunOptions& options,
                const RunContext& context) {
  const Stopwatch clock;
  const CycleOptions cycle_options = CycleRunOptions{options.accuracy}.ToCycleOptions();
  IprcOptions iprc_options = options.iprc;
  iprc_options.accuracy = options.accuracy;
  iprc_options.Validate();
  auto run = StartRecord<IprcRun>("iprc", model, options);
  StagedOutput stage(context);
  if (FindCycleOrStop(run, stage, cycle_options, options, context)) {
    run.iprc = ComputeIprc(model, run.cycle, iprc_options);
    if (!run.iprc.ok()) run.status = AdjointFailureStatus(run.iprc);  // its samples so far stay
    if (stage.active()) {
      run.output = stage.Commit(WriteIprcOutput(stage.dir(), model, cycle_options, iprc_options,
                                           run.cycle, run.iprc,
                                           ProvenanceOf(*context.output, options)));
    }
  }
  run.seconds = clock.Seconds();
  return run;
}

std::string IprcRun::ResultsReport() const {
  std::ostringstream out;
  if (cycle.ok()) {
    out << model->name() << ": iPRC at " << options.iprc.phases << " phases ("
        << iprc.samples.size() << " samples with both sides of each event) in "
        << Significant(iprc.seconds * 1e3, 3) << " ms ("
        << Significant((cycle.seconds + iprc.seconds) * 1e3, 3) << " ms in all)\n";
    out << "  diagnostics: max |z . F - 1| " << Significant(iprc.max_normalization_error, 2)
        << ", periodicity error " << Significant(iprc.periodicity_error, 2);
    if (cycle.SlidesAlongASurface()) {
      out << ", max |z . d| on sliding " << Significant(iprc.max_sliding_constraint, 2);
    }
    out << "\n";
    if (!iprc.warning.empty()) out << "  warning: " << iprc.warning << "\n";
  }
  return out.str();
}

std::string IprcRun::BriefReport() const {
  if (!ok()) return model->name() + ": iprc: " + StatusLine(*this);
  return model->name() + ": iPRC ok at " + std::to_string(options.iprc.phases) +
         " phases, period " + WithUnit(Significant(cycle.period, 9, true), model->spec().time_unit) +
         ", max |z . F - 1| " + Significant(iprc.max_normalization_error, 2);
}

}  // namespace nsprc
