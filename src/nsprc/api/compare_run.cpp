#include "nsprc/api/compare_run.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "nsprc/api/cycle_run.h"
#include "nsprc/api/report_text.h"
#include "nsprc/api/internal/run_steps.h"
#include "nsprc/io/cycle_output.h"
#include "nsprc/io/compare_output.h"

namespace nsprc {
namespace {

// The window scales with the rhythm: 0.1% of the period (0.54 ms for sns-hip).
constexpr double kDefaultEventWindow = 1e-3;

// "n/a" where nothing was compared.
std::string Percent(double fraction) {
  return std::isnan(fraction) ? "n/a" : Significant(100 * fraction, 2) + " %";
}

std::string AgreementReport(const ModelSpec& spec, const IprcAgreement& agreement) {
  std::ostringstream out;
  const std::string window = WithUnit(Significant(agreement.event_window, 3), spec.time_unit);
  out << "  agreement, % of each state's max |z|, at " << agreement.phases_compared << " of "
      << agreement.phases_compared + agreement.phases_near_events << " phases ("
      << agreement.phases_near_events << " within " << window << " of an event set apart):\n";
  if (agreement.phases_compared == 0) {
    out << "    (every phase is near an event: only the last column compares; see "
           "event_window)\n";
  }
  size_t width = 5;
  for (const auto& s : spec.states) width = std::max(width, s.name.size());
  out << "    " << std::left << std::setw(width + 2) << "state" << std::setw(12) << "max |z|"
      << std::setw(12) << "max diff" << std::setw(12) << "rms diff" << "max diff, all phases\n";
  for (size_t k = 0; k < spec.states.size(); ++k) {
    const ComponentAgreement& c = agreement.components[k];
    out << "    " << std::setw(width + 2) << spec.states[k].name << std::setw(12)
        << Significant(c.max_abs_z, 4) << std::setw(12) << Percent(c.max_difference)
        << std::setw(12) << Percent(c.rms_difference) << Percent(c.max_difference_all) << "\n";
  }
  return out.str();
}

// "adjoint 0.09 s (cycle included), brute force 31.2 s: 350x faster"
std::string TimesReport(const MethodTimes& times) {
  std::string text = "  adjoint " + SecondsText(times.adjoint_seconds) +
                     " (cycle included), brute force " + SecondsText(times.bruteforce_seconds) +
                     ": ";
  if (times.speedup >= 1) {
    // 350x, not 350.4x; below 10 the first decimal still says something.
    const double shown = times.speedup < 10 ? times.speedup : std::round(times.speedup);
    return text + Significant(shown, times.speedup < 10 ? 2 : 12) + "x faster\n";
  }
  return text + "the adjoint took " + Significant(1 / times.speedup, 2) + "x as long\n";
}

}  // namespace

CompareRun RunCompare(const HybridModel& model, const CompareRunOptions& options,
                      const RunContext& context) {
  const Stopwatch clock;
  ValidateFields(options);
  const CycleOptions cycle_options = CycleRunOptions{options.accuracy}.ToCycleOptions();
  const BruteForceOptions bruteforce_options =
      BruteForceRunOptions{options.accuracy, options.bruteforce}.ToBruteForceOptions();
  IprcOptions iprc_options;
  iprc_options.phases = options.bruteforce.phases;  // the same grid, compared one to one
  iprc_options.accuracy = options.accuracy;
  iprc_options.Validate();

  auto run = StartRecord<CompareRun>("compare", model, options);
  StagedOutput stage(context);
  if (!FindCycleOrStop(run, stage, cycle_options, options, context)) {
    run.seconds = clock.Seconds();
    return run;
  }
  run.adjoint = ComputeIprc(model, run.cycle, iprc_options);
  if (!run.adjoint.ok()) {  // nothing to compare the brute force with
    run.status = AdjointFailureStatus(run.adjoint);
    WriteStopped(stage, context, run, options, options.accuracy, run.cycle);
    run.seconds = clock.Seconds();
    return run;
  }
  run.bruteforce = ComputeBruteForceIprc(model, run.cycle, bruteforce_options, context.progress);
  run.status = BruteForceRunStatus(run.bruteforce);
  const double window = options.event_window.value_or(kDefaultEventWindow * run.cycle.period);
  run.agreement = CompareIprcs(run.cycle, run.adjoint, run.bruteforce, window);
  run.times = CompareMethodTimes(run.cycle, run.adjoint, run.bruteforce);
  if (stage.active()) {
    run.output = stage.Commit(WriteCompareOutput(stage.dir(), model, bruteforce_options, run.cycle, run.adjoint,
                           run.bruteforce, run.agreement, ProvenanceOf(*context.output, options)));
  }
  run.seconds = clock.Seconds();
  return run;
}

std::string CompareRun::ResultsReport() const {
  std::ostringstream out;
  if (cycle.ok() && adjoint.ok()) {
    out << model->name() << ": adjoint iPRC at " << options.bruteforce.phases << " phases in "
        << SecondsText(adjoint.seconds) << " (max |z . F - 1| "
        << Significant(adjoint.max_normalization_error, 2) << ")\n";
    out << BruteForceReport(*model, options.bruteforce, bruteforce);
    out << AgreementReport(model->spec(), agreement);
    out << TimesReport(times);
  }
  return out.str();
}

std::string CompareRun::BriefReport() const {
  if (!ok()) return model->name() + ": compare: " + StatusLine(*this);
  const std::string slower = ", brute force " + Significant(times.speedup, 3) + "x slower";
  if (agreement.phases_compared == 0) {
    double all = 0.0;
    for (const ComponentAgreement& c : agreement.components) all = std::max(all, c.max_difference_all);
    return model->name() + ": compare ok, every phase near an event (worst difference at all " +
           "phases " + Percent(all) + " of max |z|)" + slower;
  }
  return model->name() + ": compare ok, worst difference " + Percent(agreement.worst) +
         " of max |z| away from events" + slower;
}

}  // namespace nsprc
