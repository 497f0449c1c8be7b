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

// Times `work` once.
double Seconds(const std::function<void()>& work) {
  const Stopwatch clock;
  work();
  return clock.Seconds();
}

// `runs` rounds, each of which times every piece of `work` once, one after the other: a machine
// that slows down for a while slows a whole round, so a round's ratios between its pieces hold
// better than those of pieces timed in separate batches. seconds[k][i]: piece k in round i.
std::vector<std::vector<double>> SecondsInRounds(int runs,
                                                 const std::vector<std::function<void()>>& work) {
  std::vector<std::vector<double>> seconds(work.size());
  for (int i = 0; i < runs; ++i) {
    for (size_t k = 0; k < work.size(); ++k) seconds[k].push_back(Seconds(work[k]));
  }
  return seconds;
}

// Round by round, a / b.
std::vector<double> Ratios(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> ratios;
  for (size_t i = 0; i < a.size(); ++i) ratios.push_back(a[i] / b[i]);
  return ratios;
}

// " (rounds: 4.1 to 4.6)": the least and the most of a round's ratios, where there are several.
std::string SpreadText(const std::vector<double>& by_round) {
  if (by_round.size() < 2) return "";
  const auto [low, high] = std::minmax_element(by_round.begin(), by_round.end());
  return " (rounds: " + Significant(*low, 3) + " to " + Significant(*high, 3) + ")";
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

  IprcOptions iprc_options;
  iprc_options.phases = options.phases;
  const Iprc iprc = ComputeIprc(model, run.cycle, iprc_options);
  if (!iprc.ok()) {  // not timed: a failed sweep is no measure of the method
    run.status = AdjointFailureStatus(iprc);
    run.seconds = clock.Seconds();
    return run;
  }
  // The cycle found above, found again: the same deterministic work each time.
  std::vector<double> cycle_times;
  const auto end_to_end = [&](const HybridModel& m, std::vector<double>* cycle_seconds) {
    const LimitCycle found = FindModelCycle(m, {});
    if (cycle_seconds != nullptr) cycle_seconds->push_back(found.seconds);
    ComputeIprc(m, found, iprc_options);
  };
  // The median (of five rounds by default) shrugs off one round disturbed by the machine.
  const auto rounds = SecondsInRounds(
      options.runs, {[&] { OnePeriod(model, run.cycle, Recording::kEvents); },
                     [&] { OnePeriod(model, run.cycle, Recording::kFull); },
                     [&] { end_to_end(model, &cycle_times); }});
  report.one_period_events_seconds = Median(rounds[0]);
  report.one_period_dense_seconds = Median(rounds[1]);
  report.adjoint_seconds = Median(rounds[2]);
  report.cycle_seconds = Median(std::move(cycle_times));
  report.adjoint_periods_by_round = Ratios(rounds[2], rounds[0]);
  if (!options.file.empty()) {
    const auto file = MakeModel(options.file);
    if (file->num_states() != model.num_states() || file->num_parameters() != model.num_parameters()) {
      throw InputError(OptionName("file") + ": " + QuoteInput(options.file) +
                       " is not the same model as " + QuoteInput(model.name()));
    }
    const LimitCycle cycle = FindModelCycle(*file, {});
    if (!cycle.ok()) throw InputError(OptionName("file") + ": no usable cycle: " + cycle.message);
    report.file = options.file;
    const auto file_rounds = SecondsInRounds(
        options.runs, {[&] { OnePeriod(*file, cycle, Recording::kEvents); },
                       [&] { end_to_end(*file, nullptr); }});
    report.file_one_period_events_seconds = Median(file_rounds[0]);
    report.file_adjoint_seconds = Median(file_rounds[1]);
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
          << SpreadText(r.adjoint_periods_by_round) << "\n    of which the cycle "
          << Milliseconds(r.cycle_seconds) << periods(r.cycle_seconds) << ", the adjoint "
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
