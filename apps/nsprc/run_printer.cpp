#include "run_printer.h"

#include <signal.h>

#include <atomic>
#include <iostream>
#include <sstream>

#include "command.h"
#include "nsprc/api/report_text.h"
#include "nsprc/prc/parallel_for.h"

namespace nsprc::cli {
namespace {

std::atomic<bool> interrupt_requested{false};  // lock-free: safe to set in a signal handler

extern "C" void OnInterrupt(int) { interrupt_requested = true; }

// Called between work items: turns a pending signal into the library's way to stop.
void StopIfInterrupted() {
  if (interrupt_requested) throw Interrupted{};
}

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // the second signal takes the default action: the end
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool InterruptRequested() { return interrupt_requested; }

RunPrinter::RunPrinter(const std::string& label, const char* progress_unit) {
  if (progress_unit != nullptr) bar_ = std::make_unique<ProgressBar>(label, progress_unit);
}

RunContext RunPrinter::Context(OutputTarget output) {
  RunContext context;
  context.output = std::move(output);
  // Before the long part, so that the period shows while it runs.
  context.cycle_found = [](const HybridModel& model, const LimitCycle& cycle) {
    std::cout << CycleReport(model, cycle) << std::flush;
    StopIfInterrupted();
  };
  context.interrupt_requested = [] { return InterruptRequested(); };
  ProgressBar* bar = bar_.get();
  context.progress = [bar](int done, int total) {
    StopIfInterrupted();
    if (bar != nullptr) bar->Update(done, total);
  };
  return context;
}

int RunPrinter::Finish(const RunRecord& run) {
  if (bar_) bar_->Clear();
  std::cout << run.Report({.cycle = false, .status = false}) << std::flush;
  if (run.ok()) return kExitOk;
  const int code = run.status.code == "interrupted" ? kExitInterrupted : kExitNumericalFailure;
  std::istringstream lines(run.status.message.empty() ? run.status.code : run.status.message);
  for (std::string line; std::getline(lines, line);) std::cerr << "nsprc: " << line << "\n";
  return code;
}

}  // namespace nsprc::cli
