#include "run_printer.h"

#include <iostream>
#include <sstream>

#include "command.h"
#include "nsprc/api/report_text.h"

namespace nsprc::cli {

RunPrinter::RunPrinter(const std::string& label, const char* progress_unit) {
  if (progress_unit != nullptr) bar_ = std::make_unique<ProgressBar>(label, progress_unit);
}

RunContext RunPrinter::Context(OutputTarget output) {
  RunContext context;
  context.output = std::move(output);
  // Before the long part, so that the period shows while it runs.
  context.cycle_found = [](const HybridModel& model, const LimitCycle& cycle) {
    std::cout << CycleReport(model, cycle) << std::flush;
  };
  if (bar_) {
    ProgressBar* bar = bar_.get();
    context.progress = [bar](int done, int total) { bar->Update(done, total); };
  }
  return context;
}

int RunPrinter::Finish(const RunRecord& run) {
  if (bar_) bar_->Clear();
  std::cout << run.Report({.cycle = false, .status = false}) << std::flush;
  if (run.ok()) return kExitOk;
  std::istringstream lines(run.status.message.empty() ? run.status.code : run.status.message);
  for (std::string line; std::getline(lines, line);) std::cerr << "nsprc: " << line << "\n";
  return kExitNumericalFailure;
}

}  // namespace nsprc::cli
