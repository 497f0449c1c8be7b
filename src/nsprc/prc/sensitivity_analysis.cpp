#include "nsprc/prc/sensitivity_analysis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>

#include "nsprc/model/format.h"

namespace nsprc {
namespace {

using Clock = std::chrono::steady_clock;

// Runs one step, timed. `step` returns the result's status code ("ok" or a snake_case failure
// code) and message; the message is prefixed by `what` so that it says which step it was.
template <class Step>
StepStatus RunStep(const std::string& what, Step&& step) {
  const auto start = Clock::now();
  StepStatus status;
  auto [code, message] = step();
  status.status = code;
  if (status.status != "ok") status.message = what + ": " + message;
  status.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return status;
}

// What RunStep needs of a result with a status enum and a message.
template <class Result>
std::pair<std::string, std::string> Outcome(const Result& result) {
  return {ToString(result.status), result.message};
}

void CheckIndices(const HybridModel& model, const std::vector<int>& parameters) {
  for (int p : parameters) {
    if (p < 0 || p >= model.num_parameters()) {
      throw std::logic_error("parameter index out of range: " + std::to_string(p));
    }
  }
}

// Rows by |relative effect|, largest first; ties keep the order given.
void SortByEffect(PeriodSensitivities& periods, std::vector<int>& table) {
  std::stable_sort(periods.entries.begin(), periods.entries.end(),
                   [](const PeriodSensitivity& a, const PeriodSensitivity& b) {
                     return std::abs(a.relative_effect) > std::abs(b.relative_effect);
                   });
  for (size_t i = 0; i < table.size(); ++i) table[i] = periods.entries[i].parameter;
}

// |value - reference| relative to the reference, or to `resolution` where the reference is below
// it (a derivative that is zero).
double RelativeDifference(double value, double reference, double resolution = 0.0) {
  const double scale = std::max(std::abs(reference), resolution);
  if (scale > 0.0) return std::abs(value - reference) / scale;
  return value == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
}

// The adjoint's dT/dp and iSRC against check.fd: its relative difference and why they disagree.
void Compare(ParameterCheck& check, const ModelSpec& spec, const LimitCycle& cycle,
             const SensitivityAnalysis& analysis) {
  const std::string& name = spec.parameters[check.parameter].name;
  const PeriodSensitivity* period = analysis.PeriodOf(check.parameter);
  check.relative_difference = period != nullptr ? RelativeDifference(period->dT_dp, check.fd.dT_dp,
                                                                   check.fd.dT_dp_resolution)
                                                : std::numeric_limits<double>::quiet_NaN();
  check.disagreement =
      period != nullptr ? PeriodCheckDisagreement(name, period->dT_dp, check.fd) : std::string();
  const ShapeResult* shape = analysis.ShapeOf(check.parameter);
  if (check.has_shape) {
    check.shape = CompareShapes(cycle, shape->response, check.fd, analysis.event_window);
    if (check.disagreement.empty()) check.disagreement = ShapeDisagreement(name, check.shape, spec);
  }
}

ParameterCheck Check(const HybridModel& model, const LimitCycle& cycle,
                     const SensitivityAnalysis& analysis, const SensitivityRequest& request,
                     int parameter) {
  ParameterCheck check;
  check.parameter = parameter;
  const ShapeResult* shape = analysis.ShapeOf(parameter);
  check.has_shape = shape != nullptr && shape->step.ok();
  const std::vector<double> times =
      check.has_shape ? ShapeTimesAwayFromEvents(cycle, shape->response, analysis.event_window)
                      : std::vector<double>{};
  const std::string& name = model.spec().parameters[parameter].name;
  check.step = RunStep(name + " finite differences", [&] {
    check.fd = FiniteDifferenceSensitivityOf(model, cycle, parameter, times, request.check_cycle,
                                             request.check_step);
    if (!check.fd.ok()) return Outcome(check.fd);
    Compare(check, model.spec(), cycle, analysis);
    if (check.disagreement.empty()) return Outcome(check.fd);
    // The difference at one step may be its own truncation error (a strongly curved T(p)), not
    // the adjoint's: the differences at h/2 estimate it before the adjoint is blamed.
    const FiniteDifferenceSensitivity refined =
        ExtrapolatedFromHalfStep(model, cycle, check.fd, request.check_cycle);
    if (!refined.ok()) {
      check.disagreement += " (no extrapolation from h/2: " + refined.message + ")";
      return Outcome(check.fd);
    }
    check.fd = refined;
    Compare(check, model.spec(), cycle, analysis);
    return Outcome(check.fd);
  });
  if (!check.step.ok()) check.has_shape = false;
  return check;
}

}  // namespace

double UnresolvedPeriodSensitivity(const Accuracy& accuracy, double period, double value) {
  return accuracy.rtol * period / std::max(std::abs(value), 1.0);
}

double ForwardResolution(const ShapeResponse& shape, double adjoint_dT_dp, const Accuracy& accuracy,
                         double unresolved) {
  return kCheckTolerance * std::abs(adjoint_dT_dp) +
         accuracy.InvariantTolerance() * shape.dT_dp_scale + unresolved;
}

std::string ForwardDisagreement(const std::string& parameter, const ShapeResponse& shape,
                                double adjoint_dT_dp, const Accuracy& accuracy,
                                double unresolved) {
  const double difference = std::abs(shape.dT_dp - adjoint_dT_dp);
  if (difference <= ForwardResolution(shape, adjoint_dT_dp, accuracy, unresolved)) return "";
  return "iSRC of '" + parameter + "': its forward dT/dp " + FormatNumber(shape.dT_dp) +
         " and the adjoint's " + FormatNumber(adjoint_dT_dp) +
         " differ beyond what either resolves: one of them is not right for this parameter";
}

std::string PeriodCheckDisagreement(const std::string& parameter, double adjoint_dT_dp,
                                    const FiniteDifferenceSensitivity& fd) {
  // Below the differences' resolution they cannot tell a derivative from zero; within their
  // truncation estimate, not a derivative from another.
  const double difference = std::abs(adjoint_dT_dp - fd.dT_dp);
  if (difference <= kCheckTolerance * std::abs(fd.dT_dp) + fd.dT_dp_resolution +
                        kTruncationAllowance * fd.dT_dp_truncation) {
    return "";
  }
  const std::string reference =
      fd.extrapolated ? "the periods' differences at h and h/2, extrapolated,"
                      : "the periods' central difference";
  const double scale = std::max(std::abs(fd.dT_dp), fd.dT_dp_resolution);
  std::string text = "dT/dp of '" + parameter + "': the adjoint's " + FormatNumber(adjoint_dT_dp) +
                     " and " + reference + " " + FormatNumber(fd.dT_dp) + " differ by " +
                     FormatNumber(RelativeDifference(adjoint_dT_dp, fd.dT_dp, fd.dT_dp_resolution)) +
                     " of it (beyond " + FormatNumber(kCheckTolerance);
  if (fd.extrapolated) {
    text += " and " + FormatNumber(kTruncationAllowance) + " of the truncation estimate " +
            FormatNumber(fd.dT_dp_truncation / scale);
  }
  return text + "): the adjoint's dT/dp is not right for this parameter";
}

std::string ShapeDisagreement(const std::string& parameter, const ShapeAgreement& agreement,
                              const ModelSpec& spec) {
  // The component farthest beyond what the differences' truncation estimate allows.
  int worst = -1;
  double excess = 0.0;
  for (int i = 0; i < static_cast<int>(agreement.components.size()); ++i) {
    const ShapeComponentAgreement& c = agreement.components[i];
    const double beyond = c.relative_difference - kTruncationAllowance * c.relative_truncation;
    if (worst < 0 || beyond > excess) {
      worst = i;
      excess = beyond;
    }
  }
  // Every sample near an event or the span it moves over: nothing was compared, nothing agreed.
  if (worst >= 0 && agreement.samples_compared == 0) {
    return "iSRC of '" + parameter + "': no sample lies away from the events and the spans " +
           "they move over between the perturbed cycles, so the differences cannot check it";
  }
  if (worst < 0 || excess <= kShapeCheckTolerance) return "";
  const ShapeComponentAgreement& c = agreement.components[worst];
  return "iSRC of '" + parameter + "': it and the cycles' " +
         (c.relative_truncation > 0 ? "extrapolated differences" : "central difference") +
         " differ by " + FormatNumber(c.relative_difference) + " of the state's max |gamma_1| (" +
         (worst < static_cast<int>(spec.states.size()) ? spec.states[worst].name
                                                       : std::string("?")) +
         ", beyond " + FormatNumber(kShapeCheckTolerance) +
         (c.relative_truncation > 0
              ? " and " + FormatNumber(kTruncationAllowance) + " of the truncation estimate " +
                    FormatNumber(c.relative_truncation)
              : std::string()) +
         "): the iSRC is not right for this parameter";
}

const PeriodSensitivity* SensitivityAnalysis::PeriodOf(int parameter) const {
  if (!periods_step.ok()) return nullptr;
  for (const PeriodSensitivity& e : periods.entries) {
    if (e.parameter == parameter) return &e;
  }
  return nullptr;
}

const ShapeResult* SensitivityAnalysis::ShapeOf(int parameter) const {
  for (const ShapeResult& s : shapes) {
    if (s.parameter == parameter) return &s;
  }
  return nullptr;
}

const ParameterCheck* SensitivityAnalysis::CheckOf(int parameter) const {
  for (const ParameterCheck& c : checks) {
    if (c.parameter == parameter) return &c;
  }
  return nullptr;
}

StepStatus SensitivityAnalysis::Overall() const {
  const auto failed = [](const char* status, const StepStatus& step) {
    return StepStatus{status, step.message, step.seconds};
  };
  if (!iprc_step.ok()) return failed("iprc_failed", iprc_step);
  if (!periods_step.ok()) return failed("period_sensitivity_failed", periods_step);
  for (const ShapeResult& s : shapes) {
    if (!s.step.ok()) return failed("isrc_failed", s.step);
  }
  for (const ShapeResult& s : shapes) {
    if (!s.disagreement.empty()) return {"isrc_failed", s.disagreement, s.step.seconds};
  }
  for (const ParameterCheck& c : checks) {
    if (!c.step.ok()) return failed("check_failed", c.step);
  }
  for (const ParameterCheck& c : checks) {
    if (!c.disagreement.empty()) return {"check_failed", c.disagreement, c.step.seconds};
  }
  return {};
}

SensitivityAnalysis AnalyzeSensitivity(const HybridModel& model, const LimitCycle& cycle,
                                       const SensitivityRequest& request) {
  if (!cycle.ok()) throw std::logic_error("AnalyzeSensitivity needs a stable cycle");
  request.options.Validate();
  CheckIndices(model, request.table);
  CheckIndices(model, request.shapes);
  SensitivityAnalysis analysis;
  analysis.event_window = request.event_window * cycle.period;
  analysis.table = request.table;

  IprcOptions iprc_options;
  iprc_options.phases = request.options.phases;
  iprc_options.accuracy = request.options.accuracy;
  analysis.iprc_step = RunStep("iPRC", [&] {
    analysis.iprc = ComputeIprc(model, cycle, iprc_options);
    return std::pair<std::string, std::string>{analysis.iprc.code(), analysis.iprc.message};
  });
  if (!analysis.iprc_step.ok()) return analysis;  // every later step needs z

  analysis.periods_step = RunStep("period sensitivities", [&] {
    analysis.periods =
        ComputePeriodSensitivities(model, cycle, analysis.iprc, request.table, request.options);
    return Outcome(analysis.periods);
  });
  if (analysis.periods_step.ok() && request.sort_by_effect) {
    SortByEffect(analysis.periods, analysis.table);
  }

  for (int p : request.shapes) {
    ShapeResult shape;
    shape.parameter = p;
    shape.step = RunStep("iSRC of " + model.spec().parameters[p].name, [&] {
      shape.response = ComputeShapeResponse(model, cycle, analysis.iprc, p, request.options);
      return Outcome(shape.response);
    });
    if (const PeriodSensitivity* period = analysis.PeriodOf(p); shape.step.ok() && period) {
      shape.forward_relative_difference = RelativeDifference(shape.response.dT_dp, period->dT_dp);
      const double unresolved = UnresolvedPeriodSensitivity(request.options.accuracy, cycle.period,
                                                            model.parameters()[p]);
      shape.forward_resolution = ForwardResolution(shape.response, period->dT_dp,
                                                   request.options.accuracy, unresolved);
      shape.disagreement = ForwardDisagreement(model.spec().parameters[p].name, shape.response,
                                               period->dT_dp, request.options.accuracy, unresolved);
    }
    analysis.shapes.push_back(std::move(shape));
  }

  if (request.check) {
    for (int p : analysis.table) {
      analysis.checks.push_back(Check(model, cycle, analysis, request, p));
    }
  }
  return analysis;
}

}  // namespace nsprc
