#include "nsprc/prc/parameter_sweep.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/model/option_fields.h"
#include "nsprc/prc/model_cycle.h"
#include "nsprc/prc/parallel_for.h"
#include "nsprc/prc/rhythm_signature.h"

namespace nsprc {
namespace {

using Clock = std::chrono::steady_clock;

// Far beyond any sweep worth running, and small enough that a grid index fits an int.
constexpr long kMaxPoints = 1'000'000;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::string Quote(std::string_view s) { return QuoteInput(s); }

// A finite number as typed ('+' allowed), or InputError naming `what` and the sweep's text.
double ParseNumber(std::string_view text, const char* what, std::string_view axis) {
  const ReadNumberResult number = ReadNumber(text);
  const double value = number.value;
  if (number.outcome != ReadNumberResult::kOk) {
    throw InputError("sweep " + Quote(axis) + ": " + what + " " + Quote(text) + " is not a number");
  }
  if (!std::isfinite(value)) {
    throw InputError("sweep " + Quote(axis) + ": " + what + " must be finite, got " + Quote(text));
  }
  return value;
}

double RoundTo15Digits(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.15g", value);
  return std::strtod(text, nullptr);
}

std::string KnownParameters(const ModelSpec& spec) {
  std::string names;
  for (const auto& p : spec.parameters) names += (names.empty() ? "" : ", ") + p.name;
  return names;
}


double ObservationTime(const ModelSpec& spec) {
  return spec.default_t_end > 0 ? spec.default_t_end : 100.0;  // as the cycle search's scale
}

std::string Duration(double t, const std::string& unit) {
  std::ostringstream s;
  s.precision(6);
  s << t << UnitSuffix(unit);
  return s.str();
}

// One grid point on `local`, the worker's own copy of the model.
SweepPoint ComputePoint(HybridModel& local, const SweepOptions& options, int index,
                        std::vector<double> values) {
  const auto start = Clock::now();
  SweepPoint point;
  point.index = index;
  point.values = std::move(values);
  for (size_t a = 0; a < options.axes.size(); ++a) {
    local.SetParameter(options.axes[a].name, point.values[a]);
  }
  const LimitCycle cycle = FindModelCycle(local, options.cycle);
  point.status = FromCycleStatus(cycle.status);
  point.message = cycle.message;
  point.counters = cycle.counters;
  if (cycle.period > 0 && !cycle.multipliers.empty()) {
    point.period = cycle.period;
    point.multipliers = cycle.multipliers;
    point.max_multiplier = cycle.LargestNontrivialMultiplier();
    point.trivial_multiplier_error = cycle.trivial_multiplier_error;
    point.rhythm = RhythmSignature(local.spec(), cycle.trajectory.events);
    point.events = EventSequence(local.spec(), cycle.trajectory.events);
    point.rhythm_period = cycle.period;
  }
  if (cycle.ok()) {
    Iprc iprc = ComputeIprc(local, cycle, options.iprc);
    point.counters += iprc.counters;
    if (iprc.ok()) {
      point.max_normalization_error = iprc.max_normalization_error;
      point.iprc = std::move(iprc);
    } else {
      point.status = SweepStatus::kAdjointFailed;
      point.message = "iPRC: " + iprc.message;
    }
  } else if (cycle.status == CycleStatus::kNoOscillation && options.observe_failed_rhythms) {
    const double duration = ObservationTime(local.spec());
    const ObservedRhythm seen =
        ObserveRhythm(local, local.InitialState(), duration, options.cycle.simulation);
    point.counters += seen.counters;
    if (seen.found) {
      point.rhythm = seen.signature;
      point.events = seen.events;
      point.rhythm_period = seen.period;
      point.observed = true;
      point.message += "; but a simulation of " + Duration(duration, local.spec().time_unit) +
                       " from the initial state settles into a rhythm without it, repeating "
                       "every " +
                       Duration(seen.period, local.spec().time_unit) + " (see its rhythm)";
    }
  }
  point.seconds = Seconds(start);
  return point;
}

SweepReference ComputeReference(const HybridModel& model, const SweepOptions& options) {
  const auto start = Clock::now();
  SweepReference reference;
  const LimitCycle cycle = FindModelCycle(model, options.cycle);
  reference.status = cycle.status;
  reference.message = cycle.message;
  if (cycle.ok()) {
    reference.period = cycle.period;
    reference.rhythm = RhythmSignature(model.spec(), cycle.trajectory.events);
    reference.events = EventSequence(model.spec(), cycle.trajectory.events);
  }
  reference.seconds = Seconds(start);
  return reference;
}

RhythmMatch Match(const SweepPoint& point, const std::string& reference) {
  if (reference.empty() || point.rhythm.empty()) return RhythmMatch::kUnknown;
  return point.rhythm == reference ? RhythmMatch::kSame : RhythmMatch::kDifferent;
}

}  // namespace

SweepAxis SweepAxis::Listed(std::string name, std::vector<double> values) {
  if (values.empty()) throw InputError("sweep of " + Quote(name) + ": no values");
  SweepAxis axis;
  axis.name = std::move(name);
  axis.start = values.front();
  axis.stop = values.back();
  // Beyond the grid's limit the count is capped, and Validate names the excess.
  axis.count = static_cast<int>(std::min<size_t>(values.size(), kMaxPoints + 1));
  axis.listed = std::move(values);
  return axis;
}

std::vector<double> SweepAxis::Values() const {
  if (!listed.empty()) return listed;
  if (count <= 1) return {start};
  std::vector<double> values(count);
  for (int i = 0; i < count; ++i) {
    values[i] = i == 0           ? start
                : i == count - 1 ? stop
                                 : RoundTo15Digits(start + (stop - start) * i / (count - 1));
  }
  return values;
}

std::vector<double> GridPointValues(const std::vector<std::vector<double>>& axis_values,
                                    int index) {
  std::vector<double> values(axis_values.size());
  for (size_t a = axis_values.size(); a-- > 0;) {
    const int count = static_cast<int>(axis_values[a].size());
    values[a] = axis_values[a][index % count];
    index /= count;
  }
  return values;
}

std::string SweepAxis::Text() const {
  std::string text = name;
  text += '=';
  if (listed.empty()) {
    text += FormatNumber(start);
    text += ':';
    text += FormatNumber(stop);
    text += ':';
    text += std::to_string(count);
    return text;
  }
  for (size_t i = 0; i < listed.size(); ++i) {
    if (i > 0) text += ',';
    text += FormatNumber(listed[i]);
  }
  return text;
}

namespace {

constexpr const char* kAxisForms = "expected NAME=START:STOP:COUNT or NAME=V1,V2,..., e.g. "
                                   "gfb=0.02:0.4:20 or gfb=0.1,0.2,0.25";

// NAME=V1,V2,...: each value a finite number.
SweepAxis ParseListedAxis(std::string_view text, size_t eq) {
  std::vector<double> values;
  std::string_view list = text.substr(eq + 1);
  for (;;) {
    const size_t comma = list.find(',');
    values.push_back(ParseNumber(list.substr(0, comma), "value", text));
    if (comma == std::string_view::npos) break;
    list.remove_prefix(comma + 1);
    if (values.size() > static_cast<size_t>(kMaxPoints)) {
      throw InputError("sweep " + Quote(text) + ": more than " + std::to_string(kMaxPoints) +
                       " values");
    }
  }
  return SweepAxis::Listed(std::string(text.substr(0, eq)), std::move(values));
}

}  // namespace

SweepAxis ParseSweepAxis(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw InputError("sweep " + Quote(text) + ": " + kAxisForms);
  }
  if (text.find(':', eq) == std::string_view::npos) return ParseListedAxis(text, eq);
  std::vector<std::string_view> fields;
  std::string_view range = text.substr(eq + 1);
  for (size_t colon; (colon = range.find(':')) != std::string_view::npos;) {
    fields.push_back(range.substr(0, colon));
    range.remove_prefix(colon + 1);
  }
  fields.push_back(range);
  if (fields.size() != 3) throw InputError("sweep " + Quote(text) + ": " + kAxisForms);
  SweepAxis axis;
  axis.name = std::string(text.substr(0, eq));
  axis.start = ParseNumber(fields[0], "START", text);
  axis.stop = ParseNumber(fields[1], "STOP", text);
  const std::string_view count = fields[2];
  long value = 0;
  const auto [end, ec] = std::from_chars(count.data(), count.data() + count.size(), value);
  if (count.empty() || ec != std::errc() || end != count.data() + count.size()) {
    throw InputError("sweep " + Quote(text) + ": COUNT " + Quote(count) + " is not a whole number");
  }
  if (value < 1 || value > kMaxPoints) {
    throw InputError("sweep " + Quote(text) + ": COUNT must be from 1 to " +
                     std::to_string(kMaxPoints) + ", got " + std::string(count));
  }
  axis.count = static_cast<int>(value);
  return axis;
}

void SweepOptions::Validate(const HybridModel& model) const {
  const ModelSpec& spec = model.spec();
  if (axes.empty()) {
    throw InputError("a sweep needs at least one parameter: NAME=START:STOP:COUNT or NAME=V1,V2,...");
  }
  std::set<std::string> seen;
  long points = 1;
  for (const SweepAxis& axis : axes) {
    const std::string text = Quote(axis.Text());
    if (spec.ChoiceIndex(axis.name) >= 0) {
      throw InputError("sweep " + text + ": " + Quote(axis.name) +
                       " is a choice, not a parameter; choices cannot be swept (set one for the "
                       "whole sweep instead)");
    }
    if (spec.ParameterIndex(axis.name) < 0) {
      throw InputError("sweep " + text + ": unknown parameter " + Quote(axis.name) + " of model " +
                       Quote(spec.name) + " (known: " + KnownParameters(spec) + ")");
    }
    if (!seen.insert(axis.name).second) {
      throw InputError("sweep " + text + ": parameter " + Quote(axis.name) + " is swept twice");
    }
    if (!axis.listed.empty()) {
      if (axis.listed.size() > static_cast<size_t>(kMaxPoints)) {
        throw InputError("sweep of " + Quote(axis.name) + ": more than " +
                         std::to_string(kMaxPoints) + " values");
      }
      for (const double value : axis.listed) {
        if (!std::isfinite(value)) {
          throw InputError("sweep " + text + ": every value must be finite, got " +
                           FormatNumber(value));
        }
      }
      if (axis.count != static_cast<int>(axis.listed.size()) || axis.start != axis.listed.front() ||
          axis.stop != axis.listed.back()) {
        throw std::logic_error("SweepAxis: start, stop and count do not follow the listed values");
      }
    } else if (!std::isfinite(axis.start) || !std::isfinite(axis.stop)) {
      throw InputError("sweep " + text + ": START and STOP must be finite");
    }
    if (axis.count < 1) {
      throw InputError("sweep " + text + ": COUNT must be at least 1, got " +
                       std::to_string(axis.count));
    }
    if (axis.listed.empty() && axis.count == 1 && axis.stop != axis.start) {
      throw InputError("sweep " + text +
                       ": with COUNT = 1 the only value is START, so STOP must "
                       "equal START");
    }
    if (axis.listed.empty() && axis.count > 1 && axis.stop == axis.start) {
      throw InputError("sweep " + text + ": START equals STOP, so COUNT must be 1");
    }
    points *= axis.count;
    if (points > kMaxPoints) {
      throw InputError("the sweep's grid has more than " + std::to_string(kMaxPoints) + " points");
    }
    // Every value, so that a point outside the parameter's domain stops the sweep before it
    // starts, with the model's own message.
    const auto probe = model.Clone();
    for (const double value : axis.Values()) {
      try {
        probe->SetParameter(axis.name, value);
      } catch (const InputError& e) {
        throw InputError("sweep " + text + ": " + e.what());
      }
    }
  }
  if (shard && shard->count > points) {
    throw InputError(OptionName("shard") + " " + Quote(shard->Text()) + ": the grid has " +
                     std::to_string(points) + (points == 1 ? " point" : " points") +
                     ", fewer than its " + std::to_string(shard->count) + " shards");
  }
  ValidateFields(*this);
  cycle.Validate();
  iprc.Validate();
}

int SweepOptions::NumPoints() const {
  int points = 1;
  for (const SweepAxis& axis : axes) points *= axis.count;
  return points;
}

std::vector<int> SweepOptions::PointIndices() const {
  const SweepShard whole;  // shard 1 of 1: every point
  return shard.value_or(whole).Points(NumPoints());
}

const char* ToString(SweepStatus status) {
  switch (status) {
    case SweepStatus::kOk:
      return ToString(CycleStatus::kOk);
    case SweepStatus::kNoOscillation:
      return ToString(CycleStatus::kNoOscillation);
    case SweepStatus::kNotConverged:
      return ToString(CycleStatus::kNotConverged);
    case SweepStatus::kConvergedToEquilibrium:
      return ToString(CycleStatus::kConvergedToEquilibrium);
    case SweepStatus::kUnstable:
      return ToString(CycleStatus::kUnstable);
    case SweepStatus::kNearGrazing:
      return ToString(CycleStatus::kNearGrazing);
    case SweepStatus::kSimulationFailed:
      return ToString(CycleStatus::kSimulationFailed);
    case SweepStatus::kLinearFlowFailed:
      return ToString(CycleStatus::kLinearFlowFailed);
    case SweepStatus::kAdjointFailed:
      return "adjoint_failed";
    case SweepStatus::kInterrupted:
      return "interrupted";
  }
  return "?";
}

std::optional<SweepStatus> SweepStatusFromString(std::string_view code) {
  for (int s = 0; s < kNumSweepStatuses; ++s) {
    if (code == ToString(static_cast<SweepStatus>(s))) return static_cast<SweepStatus>(s);
  }
  return std::nullopt;
}

SweepStatus FromCycleStatus(CycleStatus status) {
  switch (status) {
    case CycleStatus::kOk:
      return SweepStatus::kOk;
    case CycleStatus::kNoOscillation:
      return SweepStatus::kNoOscillation;
    case CycleStatus::kNotConverged:
      return SweepStatus::kNotConverged;
    case CycleStatus::kConvergedToEquilibrium:
      return SweepStatus::kConvergedToEquilibrium;
    case CycleStatus::kUnstable:
      return SweepStatus::kUnstable;
    case CycleStatus::kNearGrazing:
      return SweepStatus::kNearGrazing;
    case CycleStatus::kSimulationFailed:
      return SweepStatus::kSimulationFailed;
    case CycleStatus::kLinearFlowFailed:
      return SweepStatus::kLinearFlowFailed;
  }
  throw std::logic_error("FromCycleStatus: unknown CycleStatus");
}

int ParameterSweep::Count(SweepStatus status) const {
  return static_cast<int>(std::count_if(points.begin(), points.end(),
                                        [&](const SweepPoint& p) { return p.status == status; }));
}

int ParameterSweep::CountDifferentRhythm() const {
  return static_cast<int>(std::count_if(points.begin(), points.end(), [](const SweepPoint& p) {
    return p.ok() && p.same_rhythm == RhythmMatch::kDifferent;
  }));
}

void MatchRhythms(ParameterSweep& sweep) {
  SweepReference& reference = sweep.reference;
  if (reference.point >= 0) {  // compared with a point before: find the first ok point again
    reference.point = -1;
    reference.rhythm.clear();
    reference.events.clear();
  }
  if (reference.rhythm.empty()) {
    // No cycle at the model's own values: compare with the first ok point instead.
    const auto first = std::find_if(sweep.points.begin(), sweep.points.end(),
                                    [](const SweepPoint& p) { return p.ok(); });
    if (first != sweep.points.end()) {
      reference.point = first->index;
      reference.rhythm = first->rhythm;
      reference.events = first->events;
    }
  }
  for (SweepPoint& p : sweep.points) p.same_rhythm = Match(p, reference.rhythm);
}

ParameterSweep RunParameterSweep(const HybridModel& model, const SweepOptions& options,
                                 const SweepCallback& callback) {
  options.Validate(model);
  const auto start = Clock::now();
  const std::vector<int> indices = options.PointIndices();
  const int total = static_cast<int>(indices.size());
  std::vector<std::vector<double>> axis_values;
  for (const SweepAxis& axis : options.axes) axis_values.push_back(axis.Values());

  ParameterSweep sweep;
  sweep.axes = options.axes;
  sweep.grid_points = options.NumPoints();
  sweep.shard = options.shard;
  sweep.points.resize(total);
  for (int j = 0; j < total; ++j) {  // as a point not reached reads, if interrupted
    sweep.points[j].index = indices[j];
    sweep.points[j].values = GridPointValues(axis_values, indices[j]);
    sweep.points[j].status = SweepStatus::kInterrupted;
    sweep.points[j].message = "not computed: the sweep was interrupted";
  }
  sweep.reference = ComputeReference(model, options);
  const std::string& reference_rhythm = sweep.reference.rhythm;
  // Setting a point's values must not touch the other points': one model per worker.
  std::vector<std::unique_ptr<HybridModel>> locals(ParallelThreads(total, options.threads));
  std::mutex mutex;  // serialises the callback, with its count of points done
  int done = 0;
  auto compute = [&](int worker, int j) {
    if (!locals[worker]) locals[worker] = model.Clone();
    SweepPoint point = ComputePoint(*locals[worker], options, indices[j],
                                    GridPointValues(axis_values, indices[j]));
    point.same_rhythm = Match(point, reference_rhythm);
    sweep.points[j] = std::move(point);
    if (!callback) return;
    std::lock_guard<std::mutex> lock(mutex);
    callback(sweep.points[j], ++done, total);
  };
  sweep.threads = ParallelThreads(total, options.threads);
  try {
    ParallelFor(total, options.threads, compute);
  } catch (const Interrupted&) {
    sweep.interrupted = true;
  }

  MatchRhythms(sweep);
  for (const SweepPoint& p : sweep.points) sweep.counters += p.counters;
  sweep.seconds = Seconds(start);
  return sweep;
}

}  // namespace nsprc
