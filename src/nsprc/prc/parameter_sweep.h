#pragma once

#include <complex>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nsprc/prc/adjoint_iprc.h"
#include "nsprc/prc/sweep_shard.h"

namespace nsprc {

// One swept parameter: `count` equally spaced values from `start` to `stop` inclusive, or the
// values listed (any spacing and order, as numpy.linspace or a hand-picked set gives them).
struct SweepAxis {
  std::string name;
  double start = 0.0;
  double stop = 0.0;
  int count = 1;
  // The explicit values in the order given; empty: the range. Start, stop and count then follow
  // them (first, last, how many), so that what reads a range reads a list alike.
  std::vector<double> listed;

  static SweepAxis Listed(std::string name, std::vector<double> values);
  // The values: the listed ones as given; of a range the end points exactly as given and the
  // interior ones rounded to 15 significant digits, so that 0.02:0.4:20 gives 0.04 rather than
  // 0.039999999999999994.
  std::vector<double> Values() const;
  // NAME=START:STOP:COUNT, or NAME=V1,V2,... with each value's shortest exact text, so that the
  // text reads back as the same axis (summary.json keeps the axes as text).
  std::string Text() const;
};

// The swept parameters' values at grid point `index`, given each axis' Values(): the last axis
// varies fastest.
std::vector<double> GridPointValues(const std::vector<std::vector<double>>& axis_values,
                                    int index);

// Parses NAME=START:STOP:COUNT or NAME=V1,V2,... (one value or more). COUNT = 1 means START
// alone, and then STOP must equal START; COUNT > 1 needs STOP != START (either may be the
// larger). Throws InputError naming the text.
SweepAxis ParseSweepAxis(std::string_view text);

struct SweepOptions {
  // The grid is the Cartesian product of the axes; the last axis varies fastest.
  std::vector<SweepAxis> axes;
  CycleOptions cycle;
  IprcOptions iprc;
  int threads = 0;  // 0: every hardware thread
  // For a point whose cycle search finds no phase-reference event, simulate from the initial
  // state and name the rhythm it settles into, if any (see ObserveRhythm).
  bool observe_failed_rhythms = true;
  // Only this shard's points (see SweepShard); none: the whole grid.
  std::optional<SweepShard> shard;

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    visit({"threads", "Worker threads (0: every hardware thread)", NonNegative()}, self.threads);
  }

  // Throws InputError naming the problem: no axes, a name that is not a parameter of `model` (or
  // is a choice), a name swept twice, a grid that is too large, a value outside the parameter's
  // domain, more shards than points, or bad cycle / iPRC options.
  void Validate(const HybridModel& model) const;
  int NumPoints() const;  // of the whole grid
  // The grid points this sweep computes, in grid order: all of them, or the shard's.
  std::vector<int> PointIndices() const;
};

enum class SweepStatus {
  kOk,
  kNoOscillation,  // the CycleStatus values other than kOk ...
  kNotConverged,
  kConvergedToEquilibrium,
  kUnstable,
  kNearGrazing,
  kSimulationFailed,
  kLinearFlowFailed,  // ... (the monodromy could not be computed)
  kAdjointFailed,     // the cycle is ok but the iPRC's adjoint sweep stopped (see the message)
  kInterrupted,       // not computed: the sweep was stopped before this point
};
// snake_case codes: those of CycleStatus, "adjoint_failed" and "interrupted".
const char* ToString(SweepStatus status);
// The status of a code ToString gives; nullopt for any other text.
std::optional<SweepStatus> SweepStatusFromString(std::string_view code);
SweepStatus FromCycleStatus(CycleStatus status);
inline constexpr int kNumSweepStatuses = 10;

enum class RhythmMatch { kUnknown, kSame, kDifferent };

struct SweepPoint {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  int index = 0;
  std::vector<double> values;  // of the swept parameters, in axis order
  SweepStatus status = SweepStatus::kOk;
  std::string message;
  // From the cycle search, when it got that far (ok and unstable points), else NaN.
  double period = kNaN;
  std::vector<std::complex<double>> multipliers;
  double max_multiplier = kNaN;  // largest modulus besides the trivial multiplier
  double trivial_multiplier_error = kNaN;
  // From the iPRC (ok points).
  double max_normalization_error = kNaN;  // max |z . F - 1|
  std::optional<Iprc> iprc;
  // The rhythm (RhythmSignature) and all its events in order (EventSequence): of the cycle (ok
  // and unstable points), or of the rhythm observed in a simulation (no_oscillation points,
  // `observed`); empty if none.
  std::string rhythm;
  std::string events;
  double rhythm_period = kNaN;  // the period, or the observed rhythm's repeat time
  bool observed = false;
  RhythmMatch same_rhythm = RhythmMatch::kUnknown;  // as the reference's
  SimulationCounters counters;
  double seconds = 0.0;

  bool ok() const { return status == SweepStatus::kOk; }
};

// What "same rhythm" is compared with: the cycle at the model's values without the sweep; if that
// has no usable cycle, the first ok point.
struct SweepReference {
  CycleStatus status = CycleStatus::kOk;  // of the cycle at the model's own values
  std::string message;
  double period = 0.0;
  std::string rhythm;  // empty if there is nothing to compare with
  std::string events;
  int point = -1;  // the point used instead when the model's own values fail
  double seconds = 0.0;
};

struct ParameterSweep {
  std::vector<SweepAxis> axes;
  std::vector<SweepPoint> points;  // in grid order: all of the grid's, or a shard's own
  int grid_points = 0;             // of the whole grid
  std::optional<SweepShard> shard;  // the shard computed, if not the whole grid
  SweepReference reference;
  int threads = 1;
  SimulationCounters counters;  // all points' work
  double seconds = 0.0;         // wall-clock, reference included
  bool interrupted = false;     // stopped by Interrupted from the callback: see kInterrupted

  int Count(SweepStatus status) const;
  int CountDifferentRhythm() const;  // ok points whose rhythm differs from the reference's
};

// Sets every point's same_rhythm against the reference's rhythm or, if the cycle at the model's
// own values has none, against the first ok point's (which becomes the reference's point; of a
// shard, the shard's first). Called again on points gathered from shards, it compares them as
// the whole sweep does.
void MatchRhythms(ParameterSweep& sweep);

// Called from worker threads (serialised) as each point completes (it may throw Interrupted to
// stop the sweep: the points not reached are then kInterrupted), with its final result except
// `same_rhythm` when the reference is a point not known yet (then kUnknown until the end).
using SweepCallback = std::function<void(const SweepPoint& point, int done, int total)>;

// At each grid point (of the shard, if one is given): the model with the point's values,
// FindLimitCycle from its initial state, and if ok, ComputeIprc. Points run in parallel, each on its own copy of the model; the results
// do not depend on the thread count. A point without a stable cycle or a complete iPRC is recorded
// with its status and message. Bad options throw InputError before any computation; an exception
// from a point's numerics (a bug) or from the callback stops the sweep and is rethrown once the
// workers are done.
ParameterSweep RunParameterSweep(const HybridModel& model, const SweepOptions& options,
                                 const SweepCallback& callback = {});

}  // namespace nsprc
