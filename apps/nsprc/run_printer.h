#pragma once

// How the CLI shows a run: a progress bar on a terminal, the cycle as soon as it is found, the
// report on stdout, a failure on stderr, and the exit code.

#include <memory>
#include <string>

#include "nsprc/api/run_record.h"
#include "progress_bar.h"

namespace nsprc::cli {

// SIGINT and SIGTERM ask the run to stop: the workers finish their current item, what is done is
// written with status "interrupted", and the process exits with kExitInterrupted. A second signal
// ends the process at once.
void InstallInterruptHandlers();
bool InterruptRequested();

class RunPrinter {
 public:
  // `progress_unit`: what the progress bar counts, or nullptr for none.
  RunPrinter(const std::string& label, const char* progress_unit);

  // The context to run with: progress and cycle hooks, and the folder to write.
  RunContext Context(OutputTarget output);
  // Prints the rest of the report and the status; returns the exit code.
  int Finish(const RunRecord& run);

 private:
  std::unique_ptr<ProgressBar> bar_;
};

}  // namespace nsprc::cli
