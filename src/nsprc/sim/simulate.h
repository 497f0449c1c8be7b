#pragma once

#include <functional>
#include <string>

#include "nsprc/model/hybrid_model.h"
#include "nsprc/sim/accuracy.h"
#include "nsprc/sim/counters.h"
#include "nsprc/sim/trajectory.h"

namespace nsprc {

enum class SimulationStatus {
  kOk,
  kGrazing,         // a crossing or landing nearly tangent to its surface
  kSurfaceSliding,  // the field points into a switching surface from both sides (Filippov sliding)
  kChattering,      // too many events in too little time
  kZeno,            // resets ever closer in time, or a reset that would fire again at once
  kBadReset,        // a reset map gave a non-finite state or one behind a hard wall
  kStepTooSmall,    // the integrator could not make progress
  kNonFinite,       // the state or the field became NaN or infinite
  kTooManySteps,
  kSolverFailure,
  kInterrupted,  // SimulationOptions::stop_requested said so
};
const char* ToString(SimulationStatus status);

enum class Recording {
  kEvents,  // events only (cheap: brute force, transients)
  kFull,    // step points, segments and dense output as well
};

struct SimulationOptions {
  Accuracy accuracy;
  Recording recording = Recording::kFull;
  // Also integrate the variational equation (CVODES forward sensitivities, saltation matrices at
  // every event): SimulationResult::variational is then d x(t_end) / d x(t_begin).
  bool variational = false;
  double max_step = 0.0;        // 0: no limit
  long max_steps = 10'000'000;  // internal steps per run
  // Chattering: this many consecutive events within chatter_window x (t_end - t0).
  int chatter_events = 50;
  double chatter_window = 1e-9;
  // Asked every 1024 steps (from the integrating thread, so it must be thread-safe):
  // true stops the run with status kInterrupted, what it integrated kept (Ctrl-C in a long
  // simulation or cycle search, which has no work items to stop between).
  std::function<bool()> stop_requested;

  void Validate() const;  // throws InputError naming the bad option
};

struct SimulationResult {
  SimulationStatus status = SimulationStatus::kOk;
  std::string message;  // empty when ok
  double t_begin = 0.0;
  double t_end = 0.0;   // where the run stopped (the requested end unless it failed)
  Vector final_state;
  DiscreteState final_discrete;
  Trajectory trajectory;
  Matrix variational;  // only with SimulationOptions::variational
  SimulationCounters counters;
  double seconds = 0.0;  // wall-clock time of the integration

  bool ok() const { return status == SimulationStatus::kOk; }
};

// Integrates the hybrid model from (t0, x0) to t_end, locating and resolving every event.
// Throws InputError for bad input (options, a non-finite or wall-violating x0, t_end <= t0);
// expected numerical failures come back in the result's status and message.
SimulationResult Simulate(const HybridModel& model, const Vector& x0, double t0, double t_end,
                          const SimulationOptions& options = {});

}  // namespace nsprc
