#include "nsprc/orbit/newton_shooting.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "nsprc/model/active_field.h"
#include "nsprc/model/errors.h"
#include "nsprc/orbit/cycle_measures.h"
#include "nsprc/orbit/midpoint_newton.h"
#include "nsprc/sim/saltation.h"
#include "nsprc/sim/state_error.h"

namespace nsprc {
namespace {

// Puts a Newton iterate back on the walls its discrete state slides along (they are affine: one
// step each): a start that was not quite on them (a coarse transient's) would otherwise step off,
// possibly beyond the wall.
void ProjectOntoSlidingWalls(const HybridModel& model, const DiscreteState& d, Vector& x) {
  Vector grad(model.num_states());
  for (int j = 0; j < model.num_walls(); ++j) {
    const double c = model.Wall(j, d, x.data());
    if (!d.Sliding(j) && c >= 0) continue;  // beyond a wall it does not slide on: back onto it
    model.WallGradient(j, d, x.data(), grad.data());
    const double norm2 = grad.squaredNorm();
    if (norm2 > 0) x -= c / norm2 * grad;
  }
}

// A Newton step may carry the iterate across a switching surface: its discrete state then takes
// the side it is on (the phase section's own side stays as the projection left it). On a
// surface to within the state's error (a reset that keeps the position on its guard leaves the
// state on every surface through it) the side stays the one the return left. False if the step
// went beyond a reset's guard to a side the last period never visited (crossing the guard resets
// the state away from it: a neuron past its threshold would never fire); a reset that keeps the
// state on its guard (a hopper's touchdown) visits the far side, where iterates may go.
bool MatchSides(const HybridModel& model, const Accuracy& accuracy, DiscreteState& d,
                const Vector& x, const Trajectory& last_period) {
  const int section = model.spec().phase_reference.surface;
  const std::vector<double> tolerances = StateAbsoluteTolerances(model.spec(), accuracy);
  const Vector atol = Eigen::Map<const Vector>(tolerances.data(), x.size());
  Vector grad(x.size());
  for (int k = 0; k < model.num_surfaces(); ++k) {
    if (k == section) continue;
    const double g = model.Surface(k, d, x.data());
    model.SurfaceGradient(k, d, x.data(), grad.data());
    constexpr double kOnSurface = 10.0;  // times the state's error, as a landing's contact
    if (std::abs(g) <= kOnSurface * ErrorAcross(grad, x, accuracy.rtol, atol)) continue;
    const int side = g >= 0 ? 1 : -1;
    if (side != d.side[k] && model.spec().surfaces[k].IsResetGuard(side) &&
        std::none_of(last_period.segments.begin(), last_period.segments.end(),
                     [&](const Segment& s) { return s.discrete.side[k] == side; })) {
      return false;
    }
    d.side[k] = side;
  }
  return true;
}

// Keeps a Newton iterate on the phase section, on the side the flow leaves it to, so that the
// integration from it does not see the section again at once. For a liftoff reference the section
// is where the wall's push h = n . F_free vanishes on the wall c = 0: both are imposed (minimum-
// norm Gauss-Newton steps), and the iterate is nudged along the wall to h >= 0, the free side.
void ProjectOntoSection(const HybridModel& model, ActiveField& active, const DiscreteState& d,
                        Vector& x) {
  const PhaseReference& ref = model.spec().phase_reference;
  const int n = model.num_states();
  Vector grad(n);
  if (ref.liftoff_wall >= 0) {
    const int j = ref.liftoff_wall;
    Matrix jacobian(n, n), constraints(2, n);
    Vector push_gradient(n);
    Vector residual(2);
    auto evaluate = [&] {
      model.WallGradient(j, d, x.data(), grad.data());
      model.FreeJacobian(d, x.data(), jacobian.data());
      push_gradient = jacobian.transpose() * active.WallNormal(j, d, x.data());
      constraints.row(0) = grad.transpose();
      constraints.row(1) = push_gradient.transpose();
      residual << model.Wall(j, d, x.data()), active.WallPush(j, d, x.data());
    };
    for (int i = 0; i < 3; ++i) {
      evaluate();
      x -= constraints.completeOrthogonalDecomposition().solve(residual);
    }
    evaluate();
    // Along the wall: the push's gradient with the wall's normal part removed.
    const Vector normal = grad.normalized();
    Vector along = push_gradient - push_gradient.dot(normal) * normal;
    if (along.norm() == 0) return;
    along.normalize();
    for (int i = 0; i < 8 && active.WallPush(j, d, x.data()) < 0; ++i) {
      x += std::ldexp(1.0, i) * 1e-16 * std::max(1.0, x.norm()) * along;
    }
    return;
  }
  model.SurfaceGradient(ref.surface, d, x.data(), grad.data());
  x -= model.Surface(ref.surface, d, x.data()) / grad.squaredNorm() * grad;
  for (int i = 0; i < 8 && model.Surface(ref.surface, d, x.data()) * ref.direction < 0; ++i) {
    // Doubling nudges from about an ulp of |x|: the smallest moves that can flip the sign of g.
    x += ref.direction * std::ldexp(1.0, i) * 1e-16 * std::max(1.0, x.norm()) * grad.normalized();
  }
}

// The monodromy of `trajectory` into out.monodromy, with its step propagators kept for the
// adjoint (unless they outgrow kMaxStoredPropagatorDoubles); `coarse` for a Newton step only
// (Monodromy), without them.
// With `stream` (of the same coarseness), what it swept while `trajectory` was recorded.
bool ComputeMonodromy(const HybridModel& model, const Trajectory& trajectory,
                      const Accuracy& accuracy, Shooting& out, bool coarse = false,
                      MonodromyStream* stream = nullptr) {
  auto propagators = coarse ? nullptr : std::make_shared<StepPropagators>();
  MonodromyResult monodromy = stream ? stream->Finish(trajectory, propagators.get())
                                     : Monodromy(model, trajectory, propagators.get(), coarse);
  if (!monodromy.propagators_kept) propagators = nullptr;
  if (!monodromy.ok()) {
    out.message = monodromy.message;
    return false;
  }
  out.monodromy = std::move(monodromy.matrix);
  out.monodromy_coarse = coarse;
  out.before_return = std::move(monodromy.before_return);
  if (propagators) propagators->accuracy = accuracy;
  out.propagators = std::move(propagators);
  return true;
}

// 1 - |mu| of the largest non-trivial Floquet multiplier of `monodromy`: how much of its
// distance from the cycle one return takes off a state.
double ContractionGap(const Matrix& monodromy) {
  const Multipliers mu = SortedMultipliers(monodromy);
  const auto trivial = Trivial(mu);
  for (auto it = mu.begin(); it != mu.end(); ++it) {
    if (it != trivial) return std::max(1.0 - std::abs(*it), 0.0);
  }
  return 1.0;  // one state: nothing but the flow's direction
}

// The derivative of the return map at the last iterate (see Shoot).
Matrix ReturnMapDerivative(const ModelSpec& spec, const Shooting& out) {
  const Trajectory& tr = out.one.trajectory;
  const size_t reference = PhaseReferenceIndex(spec, tr);
  const Event& back = tr.events[reference];
  const int n = static_cast<int>(back.x.size());
  if (back.IsReset()) {
    // The guard is met where the arriving field carries the state (the first event of the
    // return's instant, before any jump), and the reset maps that point:
    // DP = DR (I - F_arrive n^T / n.F_arrive) Phi-.
    size_t first = reference;
    while (first > 0 && tr.events[first - 1].t == back.t) --first;
    const Vector& arrive = tr.events[first].field_before;
    const Matrix on_guard =
        Matrix::Identity(n, n) - arrive * back.normal.transpose() / back.normal.dot(arrive);
    // The events after it at that instant (another instance's reset) follow it.
    Matrix after = Matrix::Identity(n, n);
    for (size_t e = reference + 1; e < tr.events.size(); ++e) {
      after = SaltationMatrix(tr.events[e]) * after;
    }
    return after * back.reset_jacobian * on_guard * out.before_return;
  }
  const Matrix section = Matrix::Identity(n, n) - back.field_after * back.normal.transpose() /
                                                      back.normal.dot(back.field_after);
  return section * out.monodromy;
}

// Solves P(x) = x. The return map's derivative is DP = (I - F- n^T / n.F-) Phi- with Phi- the flow
// up to the return and F- the field that carries the state onto the section. The monodromy
// M = S Phi- includes the saltation matrix S of the return itself (the identity at a marker, kink
// or liftoff, not at a jump surface); since n^T S = (n.F+ / n.F-) n^T,
// (I - F- n^T / n.F-) = (I - F+ n^T / n.F+) S, so DP = (I - F+ n^T / n.F+) M: the section
// projector pairs with the field after the return.
//
// `rough_start`: x is a coarse return (a network's predicted start), likely some
// kRoughStartResidual or more from the cycle, so the first iterate is integrated at kLooseRtol
// only (if it is closer, it is integrated again accurately). Its step lands within the loose
// integration's error (about 10 kLooseRtol on the chains) of where an accurate iterate's would,
// some C r^2 from the cycle (C of several hundred on the chains: 3.5e-6 from the 10-joint
// chain's start at 6.8e-5); the next step, from the midpoint (MidpointNewtonStep), closes the
// cycle from there. With the plain Newton step the loose iterate had to be integrated at 1e-9:
// at 1e-8 sns-chain-4 and at 1e-7 the 10-joint chain needed an iteration more.
constexpr double kLooseRtol = 1e-7;
// The loose integration's error over a period: a start closer than that would be moved away by
// the loose step. From a start farther, the loose step leaves the next two iterates as much to
// do as an accurate one would (the first of them from closer than its own step lands, unless
// the start is well within the tolerance's square root).
constexpr double kRoughStartResidual = 10 * kLooseRtol;

}  // namespace

Shooting Shoot(const HybridModel& model, Vector x, DiscreteState d, double period_guess,
               const CycleOptions& options, const Vector& weights, bool rough_start,
               SimulationCounters& counters) {
  const Accuracy& accuracy = options.simulation.accuracy;
  Shooting out;
  ActiveField active(model);
  double previous_residual = INFINITY, residual_before = INFINITY;
  // The weighted lengths of the last Newton step and of the one before it.
  double last_step = INFINITY, step_before = INFINITY;
  int stalls = 0;
  Matrix previous_dp;  // DP at previous_x, once there is one
  // The monodromy comes from the recorded period afterwards (a Magnus sweep), several times
  // cheaper than integrating the variational equation alongside.
  SimulationOptions recorded = options.simulation;
  recorded.recording = Recording::kFull;
  recorded.variational = false;
  SimulationOptions loose = recorded;
  loose.accuracy = accuracy.NoTighterThan(kLooseRtol);
  bool loose_iterate = rough_start && loose.accuracy.rtol > accuracy.rtol;
  Vector previous_x = x;
  DiscreteState previous_d = d;
  // The step left the model's domain (beyond a hard wall or a reset's guard): Newton is not
  // converging from here; the last iterate and its period stand, integrated again (accurately,
  // if it was the loose one), with its accurate monodromy.
  auto stand_on_last_iterate = [&] {
    x = previous_x;
    d = previous_d;
    out.one = IntegrateOnePeriod(model, x, d, 3 * period_guess, recorded);
    counters += out.one.counters;
    if (!out.one.ok()) {
      out.failure = CycleStatus::kSimulationFailed;
      out.message = "one period: " + out.one.message;
    } else {
      out.residual = RelativeDistance(out.one.trajectory.events.back().x, x, weights);
      if (!ComputeMonodromy(model, out.one.trajectory, accuracy, out)) {
        out.failure = CycleStatus::kLinearFlowFailed;
      }
    }
  };
  for (int iteration = 0;; ++iteration) {
    const SimulationOptions& these = loose_iterate ? loose : recorded;
    // The last iterate's record goes first: the new one takes its memory (on a virtual machine
    // fresh memory costs more than the integration that fills it).
    out.one = SimulationResult();
    // A network's monodromy is swept on the other core while the iterate is recorded: the
    // accurate one where Newton's quadratic convergence predicts that this one closes the cycle,
    // else the coarse one for a Newton step. The distance to the cycle shrinks by a factor that
    // squares at every step, read off the last two residuals or the last two steps; where either
    // predicts a closing residual, it is taken to. Each alone missed one of the chains: the
    // residuals 4.1e-8 at N = 8 (it closed at 3.8e-10), the steps 1.1e-8 at N = 4 (4.8e-10).
    std::optional<MonodromyStream> stream;
    if (SweepsInChunks(model)) {
      const double by_residuals =
          previous_residual * std::pow(previous_residual / residual_before, 2);
      const double by_steps = previous_residual * std::pow(last_step / step_before, 2);
      const bool likely_last = !loose_iterate && std::isfinite(residual_before) &&
                               std::min(by_residuals, by_steps) < accuracy.ReturnTolerance();
      stream.emplace(model, /*coarse=*/!likely_last, /*keep_propagators=*/likely_last);
    }
    try {
      out.one = IntegrateOnePeriod(model, x, d, 3 * period_guess, these,
                                   stream ? &*stream : nullptr);
    } catch (const InputError&) {
      if (iteration == 0) throw;
      stand_on_last_iterate();
      break;
    }
    counters += out.one.counters;
    if (!out.one.ok()) {
      out.failure = CycleStatus::kSimulationFailed;
      out.message = "one period: " + out.one.message;
      break;
    }
    out.iterations = iteration;
    // Returns that have shrunk to a point: nothing for Newton to close.
    if (Extent(out.one.trajectory, x, weights) < accuracy.StallTolerance()) {
      out.shrunk = true;
      break;
    }
    const Event& back = out.one.trajectory.events.back();
    out.residual = RelativeDistance(back.x, x, weights);
    const bool loose_first = loose_iterate;
    if (loose_iterate) {
      loose_iterate = false;
      if (out.residual < kRoughStartResidual) {
        // Closer than the loose integration resolves: the same start again, accurately.
        --iteration;
        continue;
      }
    } else {
      // Newton converges quadratically: a residual that twice in a row does not even halve has
      // hit roundoff. One such step is allowed: the first step from a transient can land off
      // the cycle in directions that contract fast (seen on chains of weakly coupled joints),
      // and the next step corrects it.
      stalls = out.residual > 0.5 * previous_residual ? stalls + 1 : 0;
    }
    bool stop = !loose_first && (out.residual < accuracy.ReturnTolerance() ||
                                       iteration >= options.max_newton_iterations || stalls >= 2);
    // The Newton step needs M only roughly (its error is quadratic in the residual anyway); the
    // cycle's own, from the last iterate, is accurate. A fresh one at every step: the coarse
    // monodromy costs half a period, and an approximate Jacobian (Broyden's update) took an
    // iteration more on chains of joints.
    // What the stream swept serves unless it is the coarse one and the cycle's is needed.
    if (stream && stream->coarse() && stop) {
      stream->Stop();
      stream.reset();
    }
    const bool coarse = stream ? stream->coarse() : !stop;
    if (!ComputeMonodromy(model, out.one.trajectory, accuracy, out, coarse,
                          stream ? &*stream : nullptr)) {
      out.failure = CycleStatus::kLinearFlowFailed;
      break;
    }
    // A return that closes is not yet the cycle where it contracts slowly: near a Hopf
    // bifurcation (|mu| = 0.99994) a residual of 1.6e-9 left the state 3e-5 from it, and z wrong
    // by as much. Newton goes on while residual / (1 - |mu|) is beyond what the iPRC resolves.
    if (stop && out.residual < accuracy.ReturnTolerance() && stalls == 0 &&
        iteration < options.max_newton_iterations) {
      const double gap = ContractionGap(out.monodromy);  // 0 where unstable: that is a status
      stop = gap == 0.0 || out.residual <= accuracy.InvariantTolerance() * gap;
    }
    if (stop) break;
    const Vector r = back.x - x;  // P(x) - x
    Matrix dp = ReturnMapDerivative(model.spec(), out);
    const Vector step = MidpointNewtonStep(dp, previous_dp, x - previous_x, weights, r);
    previous_dp = std::move(dp);
    residual_before = previous_residual;
    previous_residual = out.residual;
    step_before = last_step;
    last_step = weights.cwiseProduct(step).norm();
    previous_x = x;
    previous_d = d;
    x -= step;
    ProjectOntoSlidingWalls(model, d, x);
    // After a reset the state lies on the reset's image of the guard, not on the guard: the
    // return map itself keeps the iterates there.
    if (!out.one.trajectory.events[PhaseReferenceIndex(model.spec(), out.one.trajectory)]
             .IsReset()) {
      ProjectOntoSection(model, active, d, x);
    }
    if (!MatchSides(model, accuracy, d, x, out.one.trajectory)) {
      out.one = SimulationResult();
      stand_on_last_iterate();
      break;
    }
  }
  out.x = std::move(x);
  out.d = std::move(d);
  return out;
}

}  // namespace nsprc
