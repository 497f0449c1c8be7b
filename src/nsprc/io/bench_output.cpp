#include "nsprc/io/bench_output.h"

#include <nlohmann/json.hpp>

#include "nsprc/io/internal/json_text.h"

#include "nsprc/io/internal/output_folder.h"
#include "nsprc/io/internal/result_json.h"
#include "nsprc/io/internal/summary_json.h"

namespace nsprc {

std::filesystem::path WriteBenchJson(const std::filesystem::path& dir, const HybridModel& model,
                                     const BenchReport& report, const Provenance& provenance) {
  nlohmann::ordered_json bench = SummaryHeader(model, provenance, "bench");
  bench["accuracy"] = AccuracyJson(report.bruteforce_options.simulation.accuracy);
  bench["hardware_threads"] = report.hardware_threads;
  bench["period"] = report.period;
  bench["one_period"] = {{"runs", report.runs},
                         {"events_only_seconds", report.one_period_events_seconds},
                         {"dense_output_seconds", report.one_period_dense_seconds},
                         {"counts", CountsJson(report.one_period_counters)}};
  // Each figure also in periods (events only) of the same run: what holds on any machine.
  const double period_seconds = report.one_period_events_seconds;
  bench["one_period"]["dense_output_periods"] = report.one_period_dense_seconds / period_seconds;
  bench["adjoint"] = {{"runs", report.runs},
                      {"seconds", report.adjoint_seconds},
                      {"periods", report.adjoint_seconds / period_seconds},
                      {"cycle_seconds", report.cycle_seconds},
                      {"cycle_periods", report.cycle_seconds / period_seconds},
                      {"periods_by_round", report.adjoint_periods_by_round}};
  if (report.bruteforce_seconds > 0) {
    bench["bruteforce"] = {{"options", BruteForceOptionsJson(report.bruteforce_options)},
                           {"threads", report.bruteforce_threads},
                           {"simulations", report.bruteforce_simulations},
                           {"seconds", report.bruteforce_seconds},
                           {"periods", report.bruteforce_seconds / period_seconds}};
    bench["ratio"] = report.ratio;
  }
  if (!report.file.empty()) {
    bench["model_file"] = {
        {"file", report.file},
        {"one_period_events_only_seconds", report.file_one_period_events_seconds},
        {"adjoint_seconds", report.file_adjoint_seconds},
        {"one_period_ratio", report.file_one_period_events_seconds / report.one_period_events_seconds},
        {"adjoint_ratio", report.file_adjoint_seconds / report.adjoint_seconds}};
  }
  OutputFolder folder(dir);
  folder.Write("bench.json", JsonFileText(bench) + "\n");
  return folder.files().back();
}

}  // namespace nsprc
