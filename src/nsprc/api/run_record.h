#pragma once

// What every analysis call shares: its status, what it may report while it runs, where it writes,
// and the common part of the record it returns.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nsprc/io/gnuplot.h"
#include "nsprc/io/provenance.h"
#include "nsprc/orbit/limit_cycle.h"

namespace nsprc {

// The outcome of a run, the one status channel of the api. "ok" means the results are right to
// the requested accuracy; any other code is an expected numerical failure (docs/architecture.md
// lists them), with a message saying what stopped and where. Bad input is never a status: it
// throws InputError before anything is computed; a bug throws anything else.
struct RunStatus {
  std::string code = "ok";
  std::string message;
  bool ok() const { return code == "ok"; }
};

// Where a run writes its folder, and what to record as its provenance.
struct OutputTarget {
  std::filesystem::path dir;
  Provenance provenance;
};

// What a front end may watch while a run goes on, and where the run writes.
struct RunContext {
  // As soon as the limit cycle is found (before the long part of a run), from the calling thread.
  std::function<void(const HybridModel& model, const LimitCycle& cycle)> cycle_found;
  // (done, total) as work items complete, serialised; it may throw to cancel the run (the
  // exception propagates once the workers have stopped).
  std::function<void(int done, int total)> progress;
  // Asked now and then by what has no work items to stop between (a simulation, a cycle
  // search), from any thread: true stops it as an interrupt (SimulationOptions::stop_requested).
  std::function<bool()> interrupt_requested;
  // If set, the run writes its files here as its results come (summary.json last).
  std::optional<OutputTarget> output;
};

// The files a run wrote, and whether its plot was rendered (and why not).
struct WrittenFiles {
  std::filesystem::path dir;
  std::vector<std::filesystem::path> files;
  PlotResult plot;
  bool written() const { return !files.empty(); }
};

// Which parts of a run's text report to include (the CLI prints the cycle early and the status on
// stderr).
struct ReportParts {
  bool cycle = true;   // the limit cycle found first
  bool status = true;  // the failure line when the run is not ok
  bool files = true;   // "output: DIR/ (files)" when files were written
};

// The part of every run record: the model as configured for the run, the status, the files.
struct RunRecord {
  RunRecord() = default;
  RunRecord(const RunRecord&) = delete;
  RunRecord& operator=(const RunRecord&) = delete;
  RunRecord(RunRecord&&) = default;
  RunRecord& operator=(RunRecord&&) = default;
  virtual ~RunRecord() = default;

  std::string command;  // the analysis that made it: "iprc", "compare", ...
  std::shared_ptr<const HybridModel> model;
  RunStatus status;
  WrittenFiles output;
  double seconds = 0.0;  // wall-clock, the whole run

  bool ok() const { return status.ok(); }
  // The text the CLI prints (and Python's report()): the cycle the run started from, the run's
  // results, the status when it is not ok, and the files written.
  std::string Report(const ReportParts& parts = {}) const;
  // One line: the analysis, the status and the headline numbers.
  virtual std::string BriefReport() const = 0;

 protected:
  // The cycle reported first when it is ok (nullptr: the run does not start from one).
  virtual const LimitCycle* StartingCycle() const { return nullptr; }
  // The lines of the run's own results.
  virtual std::string ResultsReport() const = 0;
  // "  output: DIR/ (files)", empty if nothing was written.
  virtual std::string FilesText() const;
};

// "nsprc: CODE: message" style text of a failed run, for stderr; empty when ok.
std::string StatusLine(const RunRecord& run);

}  // namespace nsprc
