#include "nsprc/api/bench_run.h"

#include <algorithm>
#include <functional>
#include <sstream>
#include <thread>
#include <utility>
#include <vector>

#include "nsprc/api/bruteforce_run.h"
#include "nsprc/api/model_catalogue.h"
#include "nsprc/api/report_text.h"
#include "nsprc/model/errors.h"
#include "nsprc/api/internal/run_steps.h"
#include "nsprc/model/format.h"
#include "nsprc/prc/adjoint_iprc.h"
#include "nsprc/prc/model_cycle.h"

namespace nsprc {
namespace {

double Median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// The median of `runs` (five by default) shrugs off one run disturbed by the machine.
double MedianSeconds(int runs, const std::function<void()>& work) {
  std::vector<double> seconds;
  for (int i = 0; i < runs; ++i) {
    const Stopwatch clock;
    work();
    seconds.push_back(clock.Seconds());
  }
  return Median(std::move(seconds));
}

std::string Milliseconds(double seconds) { return Significant(seconds * 1e3, 3) + " ms"; }

SimulationResult OnePeriod(const HybridModel& model, const LimitCycle& cycle, Recording recording) {
  SimulationOptions options;
  options.recording = recording;
  return IntegrateOnePeriod(model, cycle.x0, cycle.discrete0, 3 * cycle.period, options);
}

}  // namespace

BenchRun RunBench(const HybridModel& model, const BenchRunOptions& options,
                  const RunContext& context) {
  const Stopwatch clock;
  ValidateFields(options);
  auto run = StartRecord<BenchRun>("bench", model, options);
  StagedOutput stage(context);
  BenchReport& report = run.bench;
  report.hardware_threads = static_cast<int>(std::thread::hardware_concurrency());
  report.runs = options.runs;
  report.bruteforce_options.phases = options.phases;  // the rest: the one-sided defaults

  run.cycle = FindModelCycle(model, {});
  if (!run.cycle.ok()) {
    run.status = CycleFailureStatus(run.cycle);
    run.seconds = clock.Seconds();
    return run;
  }
  report.period = run.cycle.period;
  const SimulationResult period = OnePeriod(model, run.cycle, Recording::kEvents);
  if (!period.ok()) {
    run.status = {ToString(period.status), "one period from phase zero: " + period.message};
    run.seconds = clock.Seconds();
    return run;
  }
  report.one_period_counters = period.counters;
  report.one_period_events_seconds =
      MedianSeconds(options.runs, [&] { OnePeriod(model, run.cycle, Recording::kEvents); });
  report.one_period_dense_seconds =
      MedianSeconds(options.runs, [&] { OnePeriod(model, run.cycle, Recording::kFull); });

  IprcOptions iprc_options;
  iprc_options.phases = options.phases;
  const Iprc iprc = ComputeIprc(model, run.cycle, iprc_options);
  if (!iprc.ok()) {  // not timed: a failed sweep is no measure of the method
    run.status = AdjointFailureStatus(iprc);
    run.seconds = clock.Seconds();
    return run;
  }
  // The cycle found above, found again: the same deterministic work each time.
  const auto end_to_end = [&](const HybridModel& m, double* cycle_seconds) {
    std::vector<double> cycle_times;
    const double total = MedianSeconds(options.runs, [&] {
      const LimitCycle found = FindModelCycle(m, {});
      cycle_times.push_back(found.seconds);
      ComputeIprc(m, found, iprc_options);
    });
    if (cycle_seconds != nullptr) *cycle_seconds = Median(std::move(cycle_times));
    return total;
  };
  report.adjoint_seconds = end_to_end(model, &report.cycle_seconds);
  if (!options.file.empty()) {
    const auto file = MakeModel(options.file);
    if (file->num_states() != model.num_states() || file->num_parameters() != model.num_parameters()) {
      throw InputError(OptionName("file") + ": " + QuoteInput(options.file) +
                       " is not the same model as " + QuoteInput(model.name()));
    }
    const LimitCycle cycle = FindModelCycle(*file, {});
    if (!cycle.ok()) throw InputError(OptionName("file") + ": no usable cycle: " + cycle.message);
    report.file = options.file;
    report.file_one_period_events_seconds =
        MedianSeconds(options.runs, [&] { OnePeriod(*file, cycle, Recording::kEvents); });
    report.file_adjoint_seconds = end_to_end(*file, nullptr);
  }

  if (!options.skip_bruteforce) {
    const BruteForceIprc bruteforce =
        ComputeBruteForceIprc(model, run.cycle, report.bruteforce_options, context.progress);
    report.bruteforce_seconds = bruteforce.seconds;
    report.bruteforce_threads = bruteforce.threads;
    report.bruteforce_simulations = bruteforce.simulations;
    report.ratio = bruteforce.seconds / report.adjoint_seconds;
    // An interrupted brute force's time is of part of it: no figure to compare.
    run.status = BruteForceRunStatus(bruteforce);
  }
  if (stage.active()) {
    Provenance provenance = ProvenanceOf(*context.output, options);
    const auto file = WriteBenchJson(stage.dir(), model, report, provenance);
    run.output = stage.Commit({{file}, {}});
  }
  run.seconds = clock.Seconds();
  return run;
}

std::string BenchRun::ResultsReport() const {
  std::ostringstream out;
  const BenchReport& r = bench;
  if (cycle.ok() && r.period > 0) {
    const Accuracy& accuracy = r.bruteforce_options.simulation.accuracy;
    const BruteForceOptions& bf = r.bruteforce_options;
    // Each figure also as a multiple of one period (events only), measured in the same run.
    const auto periods = [&](double seconds) {
      return " = " + Significant(seconds / r.one_period_events_seconds, 3) + " periods";
    };
    out << "nsprc bench " << model->name() << ": " << r.hardware_threads
        << " hardware threads, rtol " << FormatNumber(accuracy.rtol) << ", atol "
        << FormatNumber(accuracy.atol.all) << "\n";
    out << "  one period of " << WithUnit(Significant(cycle.period, 6), model->spec().time_unit)
        << " (" << r.one_period_counters.steps << " steps, " << r.one_period_counters.events
        << " events), median of " << r.runs << ": events only "
        << Milliseconds(r.one_period_events_seconds) << ", with dense output "
        << Milliseconds(r.one_period_dense_seconds)
        << periods(r.one_period_dense_seconds) << "\n";
    if (r.adjoint_seconds > 0) {
      out << "  analytical iPRC end to end (" << options.phases << " phases), median of "
          << r.runs << ": " << Milliseconds(r.adjoint_seconds) << periods(r.adjoint_seconds)
          << "\n    of which the cycle " << Milliseconds(r.cycle_seconds)
          << periods(r.cycle_seconds) << ", the adjoint "
          << Milliseconds(r.adjoint_seconds - r.cycle_seconds)
          << periods(r.adjoint_seconds - r.cycle_seconds) << "\n";
    }
    if (r.adjoint_seconds > 0 && r.bruteforce_seconds > 0) {
      out << "  brute-force iPRC (" << bf.phases << " phases, "
          << (bf.central ? "central" : "one-sided") << ", eps " << FormatNumber(bf.eps_rel)
          << ", settle " << bf.settle_periods << ", " << r.bruteforce_threads
          << " threads): " << SecondsText(r.bruteforce_seconds) << periods(r.bruteforce_seconds)
          << "\n";
      out << "  brute force / analytical: " << Significant(r.ratio, 3) << "x\n";
    }
    if (!r.file.empty()) {
      out << "  from the model file " << r.file << ": one period "
          << Milliseconds(r.file_one_period_events_seconds) << " ("
          << Significant(r.file_one_period_events_seconds / r.one_period_events_seconds, 3)
          << "x the model's), iPRC end to end " << Milliseconds(r.file_adjoint_seconds) << " ("
          << Significant(r.file_adjoint_seconds / r.adjoint_seconds, 3) << "x)\n";
    }
  }
  return out.str();
}

std::string BenchRun::FilesText() const {
  return output.written() ? "  output: " + output.files.front().string() + "\n" : "";
}

std::string BenchRun::BriefReport() const {
  if (!ok()) return model->name() + ": bench: " + StatusLine(*this);
  const std::string iprc = model->name() + ": iPRC end to end " +
                           Significant(bench.adjoint_seconds / bench.one_period_events_seconds, 3) +
                           " periods";
  if (bench.bruteforce_seconds == 0) return iprc;
  return iprc + ", brute force / analytical " + Significant(bench.ratio, 3) + "x";
}

}  // namespace nsprc
