#include "nsprc/orbit/limit_cycle.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

#include "nsprc/model/active_field.h"
#include "nsprc/model/errors.h"
#include "nsprc/orbit/monodromy.h"
#include "nsprc/sim/hybrid_integrator.h"

namespace nsprc {
namespace {

using Clock = std::chrono::steady_clock;

double RelativeDistance(const Vector& a, const Vector& b) {
  return (a - b).norm() / std::max(1.0, b.norm());
}

std::string PhaseReferenceName(const ModelSpec& spec) {
  const PhaseReference& ref = spec.phase_reference;
  if (ref.liftoff_wall >= 0) return "liftoff from '" + spec.walls[ref.liftoff_wall].name + "'";
  return "'" + spec.surfaces[ref.surface].name + "' crossed " +
         (ref.direction > 0 ? "upward" : "downward");
}

// Keeps a Newton iterate on the phase section, on the side the flow leaves it to, so that the
// integration from it does not see the section again at once.
void ProjectOntoSection(const HybridModel& model, const DiscreteState& d, Vector& x) {
  const PhaseReference& ref = model.spec().phase_reference;
  const int n = model.num_states();
  Vector grad(n);
  if (ref.liftoff_wall >= 0) {
    model.WallGradient(ref.liftoff_wall, d, x.data(), grad.data());
    x -= model.Wall(ref.liftoff_wall, d, x.data()) / grad.squaredNorm() * grad;
    return;
  }
  model.SurfaceGradient(ref.surface, d, x.data(), grad.data());
  x -= model.Surface(ref.surface, d, x.data()) / grad.squaredNorm() * grad;
  for (int i = 0; i < 8 && model.Surface(ref.surface, d, x.data()) * ref.direction < 0; ++i) {
    // Doubling nudges from about an ulp of |x|: the smallest moves that can flip the sign of g.
    x += ref.direction * std::ldexp(1.0, i) * 1e-16 * std::max(1.0, x.norm()) * grad.normalized();
  }
}

struct SectionReturn {
  double t;
  Vector x;
  DiscreteState discrete;
};

}  // namespace

const char* ToString(CycleStatus status) {
  switch (status) {
    case CycleStatus::kOk:
      return "ok";
    case CycleStatus::kNoOscillation:
      return "no_oscillation";
    case CycleStatus::kNotConverged:
      return "not_converged";
    case CycleStatus::kUnstable:
      return "unstable";
    case CycleStatus::kSimulationFailed:
      return "simulation_failed";
    case CycleStatus::kLinearFlowFailed:
      return "linear_flow_failed";
  }
  return "?";
}

void CycleOptions::Validate() const {
  simulation.Validate();
  if (!std::isfinite(transient_tolerance) || !(transient_tolerance > 0)) {
    throw InputError("transient_tolerance must be positive");
  }
  if (max_transient_periods < 1) throw InputError("max_transient_periods must be at least 1");
  if (!std::isfinite(max_quiet_time_factor) || !(max_quiet_time_factor > 0)) {
    throw InputError("max_quiet_time_factor must be positive");
  }
  if (max_newton_iterations < 1) throw InputError("max_newton_iterations must be at least 1");
}

SimulationResult IntegrateOnePeriod(const HybridModel& model, const Vector& x0,
                                    const DiscreteState& discrete0, double max_time,
                                    const SimulationOptions& options) {
  HybridIntegrator integrator(model, options);
  integrator.Start(0.0, x0, discrete0, max_time);
  bool returned = false;
  while (!returned && integrator.Advance(max_time) == HybridIntegrator::Progress::kEvent) {
    const auto& events = integrator.trajectory().events;
    for (size_t i = events.size() - integrator.new_events(); i < events.size(); ++i) {
      returned |= IsPhaseReference(model.spec(), events[i]);
    }
  }
  SimulationResult result = integrator.TakeResult(0.0);
  if (result.ok() && !returned) {
    result.status = SimulationStatus::kTooManySteps;
    result.message = "no return to the phase section within " + std::to_string(max_time) + " " +
                     model.spec().time_unit;
  }
  return result;
}

LimitCycle FindLimitCycle(const HybridModel& model, const Vector& x0, const CycleOptions& options) {
  options.Validate();
  const auto clock_start = Clock::now();
  const ModelSpec& spec = model.spec();
  LimitCycle cycle;
  auto finish = [&](CycleStatus status, std::string message) {
    cycle.status = status;
    cycle.message = std::move(message);
    cycle.seconds = std::chrono::duration<double>(Clock::now() - clock_start).count();
    return cycle;
  };

  // 1. Transient: run until successive returns to the section agree, first at a coarse accuracy
  // (it only has to approach the cycle), then for one more return at the requested accuracy,
  // compared with the last coarse one.
  const double time_scale = spec.default_t_end > 0 ? spec.default_t_end : 100.0;
  const double quiet_limit = options.max_quiet_time_factor * time_scale;
  std::vector<SectionReturn> returns;
  bool coarse_failed = false;
  for (const bool coarse : {true, false}) {
    SimulationOptions transient_options = options.simulation;
    transient_options.recording = Recording::kEvents;
    if (coarse) transient_options.accuracy = transient_options.accuracy.Coarse();
    HybridIntegrator transient(model, transient_options);
    if (coarse || coarse_failed) {
      transient.Start(0.0, x0, quiet_limit);
    } else {
      transient.Start(returns.back().t, returns.back().x, returns.back().discrete, quiet_limit);
    }
    const size_t first_return = returns.size();
    const size_t needed = coarse || coarse_failed ? 3 : 1;
    bool settled = false;
    while (!settled) {
      const double last = returns.empty() ? 0.0 : returns.back().t;
      const auto progress = transient.Advance(last + quiet_limit);
      if (coarse && progress != HybridIntegrator::Progress::kEvent) {
        // The coarse pass is only a shortcut: if it fails, the transient runs again, accurately.
        coarse_failed = true;
        returns.clear();
        break;
      }
      if (progress == HybridIntegrator::Progress::kFailed) {
        cycle.counters += transient.counters();
        return finish(CycleStatus::kSimulationFailed, "transient: " + transient.message());
      }
      if (progress == HybridIntegrator::Progress::kReached) {
        cycle.counters += transient.counters();
        std::ostringstream s;
        const std::string unit =
            spec.time_unit == "1" ? "" : " " + spec.time_unit;  // dimensionless
        s << "no phase-reference event (" << PhaseReferenceName(spec) << ") for " << quiet_limit
          << unit << " after t = " << last
          << ": the model settles to a fixed point or wanders off without oscillating";
        return finish(CycleStatus::kNoOscillation, s.str());
      }
      const auto& events = transient.trajectory().events;
      for (size_t i = events.size() - transient.new_events(); i < events.size() && !settled; ++i) {
        if (!IsPhaseReference(spec, events[i])) continue;
        returns.push_back({events[i].t, events[i].x, events[i].after});
        const size_t k = returns.size();
        settled =
            k - first_return >= needed &&
            RelativeDistance(returns[k - 1].x, returns[k - 2].x) < options.transient_tolerance;
        if (!settled && static_cast<int>(k) > options.max_transient_periods) {
          cycle.counters += transient.counters();
          return finish(CycleStatus::kNotConverged,
                        "the transient did not settle within " +
                            std::to_string(options.max_transient_periods) +
                            " periods (returns to the section still differ by " +
                            std::to_string(RelativeDistance(returns[k - 1].x, returns[k - 2].x)) +
                            ")");
        }
      }
    }
    cycle.counters += transient.counters();
  }
  cycle.transient_time = returns.back().t;
  cycle.transient_periods = static_cast<int>(returns.size()) - 1;
  const double period_guess = returns.back().t - returns[returns.size() - 2].t;

  // 2. Newton shooting on the section: solve P(x) = x with DP = (I - F n^T / n.F) M.
  Vector x = returns.back().x;
  DiscreteState d = returns.back().discrete;
  const int n = model.num_states();
  const Accuracy& accuracy = options.simulation.accuracy;
  double previous_residual = INFINITY;
  // The monodromy comes from the recorded period afterwards (a Magnus sweep), several times
  // cheaper than integrating the variational equation alongside.
  SimulationOptions recorded = options.simulation;
  recorded.recording = Recording::kFull;
  recorded.variational = false;
  SimulationResult one;
  for (int iteration = 0;; ++iteration) {
    one = IntegrateOnePeriod(model, x, d, 3 * period_guess, recorded);
    cycle.counters += one.counters;
    if (!one.ok()) return finish(CycleStatus::kSimulationFailed, "one period: " + one.message);
    MonodromyResult monodromy = Monodromy(model, one.trajectory);
    if (!monodromy.ok()) return finish(CycleStatus::kLinearFlowFailed, monodromy.message);
    cycle.monodromy = std::move(monodromy.matrix);
    const Event& back = one.trajectory.events.back();
    const double residual = RelativeDistance(back.x, x);
    cycle.newton_iterations = iteration;
    // Newton converges quadratically: a residual that does not even halve has hit roundoff.
    if (residual < accuracy.ReturnTolerance() || iteration >= options.max_newton_iterations ||
        residual > 0.5 * previous_residual) {
      if (residual > accuracy.StallTolerance()) {
        return finish(
            CycleStatus::kNotConverged,
            "Newton shooting stalled with a closure residual of " + std::to_string(residual));
      }
      break;  // converged, or as close as the integration accuracy allows
    }
    previous_residual = residual;
    const Matrix section = Matrix::Identity(n, n) - back.field_before * back.normal.transpose() /
                                                        back.normal.dot(back.field_before);
    const Matrix jacobian = section * cycle.monodromy - Matrix::Identity(n, n);
    x -= jacobian.fullPivLu().solve(back.x - x);
    ProjectOntoSection(model, d, x);
  }

  // 3. The cycle and its Floquet multipliers.
  cycle.x0 = x;
  cycle.discrete0 = d;
  cycle.period = one.trajectory.events.back().t;
  cycle.closure_residual = RelativeDistance(one.trajectory.events.back().x, x);
  cycle.trajectory = std::move(one.trajectory);
  Eigen::EigenSolver<Matrix> eigen(cycle.monodromy, /*computeEigenvectors=*/false);
  for (int i = 0; i < n; ++i) cycle.multipliers.push_back(eigen.eigenvalues()[i]);
  std::sort(cycle.multipliers.begin(), cycle.multipliers.end(),
            [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  const auto trivial =
      std::min_element(cycle.multipliers.begin(), cycle.multipliers.end(),
                       [](auto a, auto b) { return std::abs(a - 1.0) < std::abs(b - 1.0); });
  cycle.trivial_multiplier = *trivial;
  cycle.trivial_multiplier_error = std::abs(*trivial - 1.0);
  for (auto it = cycle.multipliers.begin(); it != cycle.multipliers.end(); ++it) {
    if (it != trivial && std::abs(*it) >= 1.0) {
      std::ostringstream s;
      s << "the cycle is not stable: Floquet multiplier " << *it << " has modulus " << std::abs(*it)
        << " >= 1";
      return finish(CycleStatus::kUnstable, s.str());
    }
  }
  return finish(CycleStatus::kOk, "");
}

}  // namespace nsprc
