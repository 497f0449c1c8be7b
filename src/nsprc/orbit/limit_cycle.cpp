#include "nsprc/orbit/limit_cycle.h"

#include "nsprc/model/format.h"
#include "nsprc/sim/state_error.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include "nsprc/model/active_field.h"
#include "nsprc/model/errors.h"
#include "nsprc/orbit/coincident_events.h"
#include "nsprc/orbit/midpoint_newton.h"
#include "nsprc/orbit/monodromy.h"
#include "nsprc/sim/hybrid_integrator.h"
#include "nsprc/sim/saltation.h"

namespace nsprc {
namespace {

using Clock = std::chrono::steady_clock;

// Distances between states are measured with state i scaled by W_i = max(atol, rtol) / atol_i:
// the identity with the defaults (atol = rtol) and with a larger atol, a state's own tolerance
// declaring its scale, and a global atol below rtol the size below which it governs (a cycle of
// amplitude 1e-6 integrated with atol 1e-16 is of size 1, not a point).
Vector StateWeights(const HybridModel& model, const Accuracy& accuracy) {
  const std::vector<double> atol = StateAbsoluteTolerances(model.spec(), accuracy);
  Vector w(model.num_states());
  for (int i = 0; i < w.size(); ++i) w[i] = std::max(accuracy.atol.all, accuracy.rtol) / atol[i];
  return w;
}

double RelativeDistance(const Vector& a, const Vector& b, const Vector& w) {
  return (w.cwiseProduct(a - b)).norm() / std::max(1.0, w.cwiseProduct(b).norm());
}

std::string PhaseReferenceName(const ModelSpec& spec) {
  const PhaseReference& ref = spec.phase_reference;
  if (ref.liftoff_wall >= 0) return "liftoff from '" + spec.walls[ref.liftoff_wall].name + "'";
  return "'" + spec.surfaces[ref.surface].name + "' crossed " +
         (ref.direction > 0 ? "upward" : "downward");
}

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

// Largest relative distance of the recorded states from x0.
double Extent(const Trajectory& trajectory, const Vector& x0, const Vector& w) {
  double extent = 0.0;
  for (const Vector& x : trajectory.states) extent = std::max(extent, RelativeDistance(x, x0, w));
  return extent;
}

// |g| / |grad g| and its threshold (see Clearance) for surface or wall `index` at x.
struct Distance {
  double distance = INFINITY;
  double threshold = 0.0;
};

class ClearanceFinder {
 public:
  ClearanceFinder(const HybridModel& model, const Accuracy& accuracy, const Trajectory& trajectory)
      : model_(model),
        accuracy_(accuracy),
        atol_(StateAbsoluteTolerances(model.spec(), accuracy)),
        trajectory_(trajectory),
        x_(model.num_states()),
        grad_(model.num_states()) {}

  // The smallest distance over the period: each dense-output piece sampled at five points, the
  // best one refined by golden-section search over it and its neighbours in the segment.
  Clearance Find(Clearance::Kind kind, int index) {
    Clearance best;
    best.kind = kind;
    best.index = index;
    best.distance = INFINITY;
    int best_segment = -1, best_piece = -1;
    const DenseOutput& dense = trajectory_.dense;
    for (size_t s = 0; s < trajectory_.segments.size(); ++s) {
      const Segment& seg = trajectory_.segments[s];
      for (int p = seg.first_piece; p < seg.end_piece; ++p) {
        for (int k = 0; k <= 4; ++k) {
          const double t = dense.t_begin(p) + (dense.t_end(p) - dense.t_begin(p)) * k / 4;
          const double d = At(kind, index, seg, p, t).distance;
          if (d < best.distance) {
            best.distance = d;
            best.t = t;
            best_segment = static_cast<int>(s);
            best_piece = p;
          }
        }
      }
    }
    if (best_segment < 0) return best;
    const Segment& seg = trajectory_.segments[best_segment];
    double a = dense.t_begin(std::max(best_piece - 1, seg.first_piece));
    double b = dense.t_end(std::min(best_piece + 1, seg.end_piece - 1));
    const double ratio = (std::sqrt(5.0) - 1) / 2;
    auto f = [&](double t) {
      return At(kind, index, seg, dense.FindPiece(t, seg.first_piece, seg.end_piece), t).distance;
    };
    double c = b - ratio * (b - a), d = a + ratio * (b - a);
    double fc = f(c), fd = f(d);
    for (int i = 0; i < 100 && b - a > 1e-15 * std::max(1.0, std::abs(b)); ++i) {
      if (fc < fd) {
        b = d, d = c, fd = fc;
        c = b - ratio * (b - a), fc = f(c);
      } else {
        a = c, c = d, fc = fd;
        d = a + ratio * (b - a), fd = f(d);
      }
    }
    const double t = fc < fd ? c : d;
    if (std::min(fc, fd) < best.distance) {
      best.distance = std::min(fc, fd);
      best.t = t;
    }
    const int piece = dense.FindPiece(best.t, seg.first_piece, seg.end_piece);
    best.threshold = At(kind, index, seg, piece, best.t).threshold;
    return best;
  }

 private:
  Distance At(Clearance::Kind kind, int index, const Segment& seg, int piece, double t) {
    trajectory_.dense.Evaluate(piece, t, x_.data());
    double g = 0;
    if (kind == Clearance::Kind::kSurface) {
      g = model_.Surface(index, seg.discrete, x_.data());
      model_.SurfaceGradient(index, seg.discrete, x_.data(), grad_.data());
    } else {
      g = model_.Wall(index, seg.discrete, x_.data());
      model_.WallGradient(index, seg.discrete, x_.data(), grad_.data());
    }
    const double norm = grad_.norm();
    Distance out;
    if (!(norm > 0)) return out;
    out.distance = std::abs(g) / norm;
    double uncertainty = 0;
    for (int i = 0; i < x_.size(); ++i) {
      uncertainty += std::abs(grad_[i]) * (accuracy_.rtol * std::abs(x_[i]) + atol_[i]);
    }
    out.threshold = accuracy_.GrazingMargin() * uncertainty / norm;
    return out;
  }

  const HybridModel& model_;
  const Accuracy& accuracy_;
  const std::vector<double> atol_;
  const Trajectory& trajectory_;
  Vector x_, grad_;
};

// Every surface the cycle does not cross and every wall it neither lands on nor slides along.
std::vector<Clearance> FindClearances(const HybridModel& model, const Accuracy& accuracy,
                                      const Trajectory& trajectory) {
  std::vector<bool> surface_met(model.num_surfaces(), false), wall_met(model.num_walls(), false);
  const std::vector<double> tolerances = StateAbsoluteTolerances(model.spec(), accuracy);
  const Vector atol = Eigen::Map<const Vector>(tolerances.data(), model.num_states());
  Vector grad(model.num_states());
  for (const Event& e : trajectory.events) {
    (e.AtSurface() ? surface_met : wall_met)[e.index] = true;
    if (!e.IsReset()) continue;
    // A reset that puts the state on a surface it then leaves (its image on the surface, the
    // field across it): met there, as at a crossing, not grazed.
    for (int k = 0; k < model.num_surfaces(); ++k) {
      model.SurfaceGradient(k, e.after, e.x.data(), grad.data());
      const double uncertainty = ErrorAcross(grad, e.x, accuracy.rtol, atol);
      const double g = model.Surface(k, e.after, e.x.data());
      if (std::abs(g) <= accuracy.GrazingMargin() * uncertainty &&
          std::abs(grad.dot(e.field_after)) > accuracy.GrazingMargin() * uncertainty) {
        surface_met[k] = true;
      }
    }
  }
  for (const Segment& seg : trajectory.segments) {
    for (int j = 0; j < model.num_walls(); ++j) {
      if (seg.discrete.Sliding(j)) wall_met[j] = true;
    }
  }
  ClearanceFinder finder(model, accuracy, trajectory);
  std::vector<Clearance> out;
  for (int k = 0; k < model.num_surfaces(); ++k) {
    if (!surface_met[k]) out.push_back(finder.Find(Clearance::Kind::kSurface, k));
  }
  for (int j = 0; j < model.num_walls(); ++j) {
    if (!wall_met[j]) out.push_back(finder.Find(Clearance::Kind::kWall, j));
  }
  return out;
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
    case CycleStatus::kConvergedToEquilibrium:
      return "converged_to_equilibrium";
    case CycleStatus::kUnstable:
      return "unstable";
    case CycleStatus::kNearGrazing:
      return "near_grazing";
    case CycleStatus::kSimulationFailed:
      return "simulation_failed";
    case CycleStatus::kLinearFlowFailed:
      return "linear_flow_failed";
  }
  return "?";
}

bool LimitCycle::SlidesAlongASurface() const {
  for (const Segment& s : trajectory.segments) {
    if (s.discrete.SlidingOnSurface()) return true;
  }
  return false;
}

double LimitCycle::LargestNontrivialMultiplier() const {
  // Sorted by decreasing modulus: the first that is not the trivial one.
  const auto trivial = std::find(multipliers.begin(), multipliers.end(), trivial_multiplier);
  for (auto it = multipliers.begin(); it != multipliers.end(); ++it) {
    if (it != trivial) return std::abs(*it);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

void LimitCycle::AddWorkOf(const LimitCycle& earlier) {
  transient_periods += earlier.transient_periods;
  transient_time += earlier.transient_time;
  newton_iterations += earlier.newton_iterations;
  counters += earlier.counters;
  seconds += earlier.seconds;
}

const Clearance* LimitCycle::NearGrazing() const {
  const Clearance* worst = nullptr;
  for (const Clearance& c : clearances) {
    if (c.near_grazing() && (!worst || c.distance * worst->threshold < worst->distance * c.threshold)) {
      worst = &c;
    }
  }
  return worst;
}

namespace {

// Newton shooting on the section from (x, d): what step 2 of FindLimitCycle computes.
struct Shooting {
  Vector x;
  DiscreteState d;
  SimulationResult one;
  Matrix monodromy;
  Matrix before_return;  // the monodromy before the return's own jumps
  std::shared_ptr<StepPropagators> propagators;  // the monodromy's steps, when kept
  double residual = INFINITY;
  int iterations = 0;
  bool shrunk = false;
  bool monodromy_coarse = false;  // out.monodromy only good for a Newton step
  CycleStatus failure = CycleStatus::kOk;  // kSimulationFailed or kLinearFlowFailed
  std::string message;
};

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

using Multipliers = std::vector<std::complex<double>>;

// The Floquet multipliers of `monodromy`, by decreasing modulus.
Multipliers SortedMultipliers(const Matrix& monodromy) {
  const Eigen::VectorXcd mu = Eigen::EigenSolver<Matrix>(monodromy, false).eigenvalues();
  Multipliers sorted(mu.data(), mu.data() + mu.size());
  std::sort(sorted.begin(), sorted.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  return sorted;
}

// The trivial one, for the flow's own direction: the one nearest 1.
Multipliers::const_iterator Trivial(const Multipliers& mu) {
  return std::min_element(mu.begin(), mu.end(), [](auto a, auto b) {
    return std::abs(a - 1.0) < std::abs(b - 1.0);
  });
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

}  // namespace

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
  if (!std::isfinite(near_cycle_period) || near_cycle_period < 0) {
    throw InputError("near_cycle_period must be finite and not negative");
  }
}

SimulationResult IntegrateOnePeriod(const HybridModel& model, const Vector& x0,
                                    const DiscreteState& discrete0, double max_time,
                                    const SimulationOptions& options, MonodromyStream* stream) {
  HybridIntegrator integrator(model, options);
  bool returned = false;
  SimulationResult result;
  try {
    integrator.Start(0.0, x0, discrete0, max_time);
    while (!returned && integrator.Advance(max_time) == HybridIntegrator::Progress::kEvent) {
      const auto& events = integrator.trajectory().events;
      for (size_t i = events.size() - integrator.new_events(); i < events.size(); ++i) {
        returned |= IsPhaseReference(model.spec(), events[i]);
      }
      if (stream && !returned) stream->Recorded(integrator.trajectory());
    }
    result = integrator.TakeResult(0.0);
    if (result.ok() && !returned) {
      result.status = SimulationStatus::kTooManySteps;
      result.message = "no return to the phase section within " +
                       WithUnit(FormatNumber(max_time), model.spec().time_unit);
    }
  } catch (...) {
    if (stream) stream->Stop();  // it reads the recording, which goes with the integrator
    throw;
  }
  return result;
}

namespace {

// Newton shooting converges from this far (relative distance from the cycle, estimated from
// the returns' contraction) once only slow modes are left.
constexpr double kNewtonReach = 1e-2;

// Whether the last returns contract slowly and steadily: the fast modes have died and what is
// left is nearly linear, where Newton closes the cycle in a few steps and the returns would take
// hundreds of periods (weakly coupled oscillators, whose relative phases relax slowly).
bool SlowAndSteady(const std::vector<SectionReturn>& returns, size_t first, const Vector& weights) {
  const size_t k = returns.size();
  if (k < first + 4) return false;
  double d[3];  // d[0]: the latest distance between successive returns
  for (int i = 0; i < 3; ++i) {
    d[i] = RelativeDistance(returns[k - 1 - i].x, returns[k - 2 - i].x, weights);
  }
  if (!(d[0] < d[1] && d[1] < d[2] && d[0] > 0.3 * d[1] && d[1] > 0.3 * d[2])) return false;
  // Returns contracting by rho per period are d rho / (1 - rho) from the cycle.
  const double rho = d[0] / d[1];
  return d[0] * rho / (1 - rho) < kNewtonReach;
}

// Below this contraction per period the returns are taken at their word: the next would agree
// with the last to d rho.
constexpr double kFastContraction = 0.1;

// Whether the last returns contract so fast that the next one would agree with the last to the
// tolerance: the coarse pass can stop one return early (a strongly contracting cycle, sns-hip's
// multipliers are 0.003, is at the coarse accuracy's floor by then).
bool NextWouldAgree(const std::vector<SectionReturn>& returns, size_t first, const Vector& weights,
                    double tolerance) {
  const size_t k = returns.size();
  if (k < first + 3) return false;
  const double d0 = RelativeDistance(returns[k - 1].x, returns[k - 2].x, weights);
  const double d1 = RelativeDistance(returns[k - 2].x, returns[k - 3].x, weights);
  if (!(d1 > 0)) return false;
  const double rho = d0 / d1;
  return rho < kFastContraction && d0 * rho < tolerance;
}

LimitCycle FindLimitCycleFrom(const HybridModel& model, const Vector& x0,
                              const CycleOptions& options, bool newton_early);

}  // namespace

LimitCycle FindLimitCycle(const HybridModel& model, const Vector& x0, const CycleOptions& options) {
  options.Validate();
  return FindLimitCycleFrom(model, x0, options, /*newton_early=*/true);
}

namespace {

LimitCycle FindLimitCycleFrom(const HybridModel& model, const Vector& x0,
                              const CycleOptions& options, bool newton_early) {
  const auto clock_start = Clock::now();
  const ModelSpec& spec = model.spec();
  LimitCycle cycle;
  const Accuracy& accuracy = options.simulation.accuracy;
  const Vector weights = StateWeights(model, accuracy);
  auto finish = [&](CycleStatus status, std::string message) {
    cycle.status = status;
    cycle.message = std::move(message);
    cycle.seconds = std::chrono::duration<double>(Clock::now() - clock_start).count();
    return std::move(cycle);  // the last use: a copy of its trajectory would cost a period
  };

  // 1. Transient: run until successive returns to the section agree, first at a coarse accuracy
  // (it only has to approach the cycle), then for one more return at the requested accuracy,
  // compared with the last coarse one.
  const double time_scale = spec.default_t_end > 0 ? spec.default_t_end : 100.0;
  const double quiet_limit = options.max_quiet_time_factor * time_scale;
  std::vector<SectionReturn> returns;
  bool coarse_failed = false;
  bool handed_over_early = false;
  const bool near = newton_early && options.near_cycle_period > 0;
  for (const bool coarse : {true, false}) {
    // Near the cycle, Newton starts from the coarse pass's last return.
    if (!coarse && near && !coarse_failed) break;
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
    const size_t needed = near ? 1 : coarse || coarse_failed ? 3 : 1;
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
        const std::string unit = UnitSuffix(spec.time_unit);
        s << "no phase-reference event (" << PhaseReferenceName(spec) << ") for " << quiet_limit
          << unit << " after t = " << last
          << ": the model settles to a fixed point or wanders off without oscillating";
        // Still switching in the window's second half, it may oscillate without ever crossing
        // its phase reference that way.
        const auto& seen = transient.trajectory().events;
        const auto others = std::count_if(seen.begin(), seen.end(), [&](const Event& e) {
          return e.t > last + 0.5 * quiet_limit;
        });
        if (others > 0) {
          s << ", or oscillates without crossing its phase reference that way (" << others
            << " other events in the last " << 0.5 * quiet_limit << unit
            << ": check [phase], a surface it crosses in the direction it crosses it)";
        }
        return finish(CycleStatus::kNoOscillation, s.str());
      }
      const auto& events = transient.trajectory().events;
      for (size_t i = events.size() - transient.new_events(); i < events.size() && !settled; ++i) {
        if (!IsPhaseReference(spec, events[i])) continue;
        // The state after every event of that instant (another instance's reset may follow),
        // as a period's return ends.
        size_t instant_end = i;
        while (instant_end + 1 < events.size() && events[instant_end + 1].t == events[i].t) {
          ++instant_end;
        }
        returns.push_back({events[i].t, events[instant_end].x, events[instant_end].after});
        const size_t k = returns.size();
        // From a start near the cycle the one return must come after most of a period: one just
        // after the start (not on the section) leaves the fast modes as they were.
        const bool enough = k - first_return >= needed &&
                            !(near && k == 1 && returns[0].t < 0.5 * options.near_cycle_period);
        const bool close = enough && k >= 2 &&
                           RelativeDistance(returns[k - 1].x, returns[k - 2].x, weights) <
                               options.transient_tolerance;
        const bool slow = coarse && newton_early && SlowAndSteady(returns, first_return, weights);
        // The prediction stands for the next return, which must be within the budget.
        const bool fast = enough && coarse && newton_early && !close &&
                          static_cast<int>(k) <= options.max_transient_periods &&
                          NextWouldAgree(returns, first_return, weights, options.transient_tolerance);
        // Near the cycle Newton always starts early (from a coarse return, or from the first
        // accurate ones if the coarse pass failed): the transient goes on if it does not close.
        if (coarse || coarse_failed) handed_over_early = near || ((slow || fast) && !close);
        // Handed over early, the accurate pass only has to bring one return to full accuracy.
        settled = enough && (close || slow || fast || near || (!coarse && handed_over_early));
        if (!settled && static_cast<int>(k) > options.max_transient_periods) {
          cycle.counters += transient.counters();
          return finish(CycleStatus::kNotConverged,
                        "the transient did not settle within " +
                            std::to_string(options.max_transient_periods) +
                            " periods (returns to the section still differ by " +
                            std::to_string(RelativeDistance(returns[k - 1].x, returns[k - 2].x, weights)) +
                            ")");
        }
      }
    }
    cycle.counters += transient.counters();
  }
  cycle.transient_time = returns.back().t;
  // Periods between returns; from a start near the cycle, the way to its one return counts too.
  cycle.transient_periods = static_cast<int>(returns.size()) - (returns.size() == 1 ? 0 : 1);
  // From the start near a cycle there is one return (the start itself need not be on the section).
  const double period_guess = returns.size() >= 2
                                  ? returns.back().t - returns[returns.size() - 2].t
                                  : std::max(returns.back().t, options.near_cycle_period);

  // 2. Newton shooting on the section.
  Shooting shot = Shoot(model, returns.back().x, returns.back().discrete, period_guess, options,
                        weights, /*rough_start=*/near && !coarse_failed, cycle.counters);
  if (shot.failure != CycleStatus::kOk) {
    cycle.newton_iterations = shot.iterations;
    return finish(shot.failure, shot.message);
  }
  Vector x = std::move(shot.x);
  DiscreteState d = std::move(shot.d);
  SimulationResult one = std::move(shot.one);
  const bool shrunk = shot.shrunk;
  const double residual = shot.residual;
  cycle.newton_iterations = shot.iterations;
  if (!shrunk) {
    cycle.monodromy = std::move(shot.monodromy);
    cycle.propagators = std::move(shot.propagators);
  }

  // 3. What was computed, kept whatever the status.
  cycle.x0 = x;
  cycle.discrete0 = d;
  cycle.period = one.trajectory.events.back().t;
  cycle.closure_residual = RelativeDistance(one.trajectory.events.back().x, x, weights);
  cycle.extent = Extent(one.trajectory, x, weights);
  cycle.trajectory = std::move(one.trajectory);
  if (shrunk) {
    std::ostringstream s;
    s << "the returns to the phase section shrink to a point near x = (" << x.transpose()
      << "): over one return the state moves by at most " << cycle.extent
      << " (relative), below " << accuracy.StallTolerance()
      << "; the transient converged to an equilibrium, and any cycle it circled is unstable (or "
         "the cycle is too small for the tolerances: give its states an atol far below its size, "
         "in the model file or per state in the atol option)";
    cycle.period = 0.0;  // no number that could be mistaken for a period
    return finish(CycleStatus::kConvergedToEquilibrium, s.str());
  }

  // 4. The Floquet multipliers.
  cycle.multipliers = SortedMultipliers(cycle.monodromy);
  const auto trivial = Trivial(cycle.multipliers);
  cycle.trivial_multiplier = *trivial;
  cycle.trivial_multiplier_error = std::abs(*trivial - 1.0);
  cycle.clearances = FindClearances(model, accuracy, cycle.trajectory);
  cycle.coincident_events = CoincidentEvents(model, accuracy, cycle.trajectory);

  // 5. The tests a cycle must pass, in the order of what they rule out.
  if (!(residual < accuracy.ReturnTolerance()) && handed_over_early) {
    // Newton did not close it from where the transient was handed over: the transient goes on
    // from its last return, to the full tolerance. The work of both counts.
    cycle.seconds = std::chrono::duration<double>(Clock::now() - clock_start).count();
    LimitCycle rest =
        FindLimitCycleFrom(model, returns.back().x, options, /*newton_early=*/false);
    rest.AddWorkOf(cycle);
    return rest;
  }
  if (!(residual < accuracy.ReturnTolerance())) {
    std::ostringstream s;
    s << "Newton shooting stopped after " << cycle.newton_iterations
      << " steps with a closure residual of " << residual << ", above the tolerance "
      << accuracy.ReturnTolerance();
    return finish(CycleStatus::kNotConverged, s.str());
  }
  const double invariant = accuracy.InvariantTolerance();
  if (!(cycle.trivial_multiplier_error <= invariant)) {
    std::ostringstream s;
    s << "no Floquet multiplier is 1 to " << invariant << ": the nearest, " << *trivial
      << ", is off by " << cycle.trivial_multiplier_error << " (the orbit is not a periodic orbit "
      << "of the flow to the requested accuracy)";
    return finish(CycleStatus::kNotConverged, s.str());
  }
  for (auto it = cycle.multipliers.begin(); it != cycle.multipliers.end(); ++it) {
    if (it != trivial && std::abs(*it) >= 1.0 - invariant) {
      std::ostringstream s;
      s << "the cycle is not stable: Floquet multiplier " << *it << " has modulus "
        << std::abs(*it) << (std::abs(*it) >= 1.0 ? " >= 1" : ", within the tolerance of 1");
      return finish(CycleStatus::kUnstable, s.str());
    }
  }
  if (const Clearance* c = cycle.NearGrazing()) {
    std::ostringstream s;
    s << "the cycle comes within " << c->distance << " of "
      << (c->kind == Clearance::Kind::kSurface ? "surface '" + spec.surfaces[c->index].name
                                               : "hard wall '" + spec.walls[c->index].name)
      << "' at t = " << c->t << " without crossing it, below what the integration resolves ("
      << c->threshold << "): the iPRC is ill-defined where the cycle nearly grazes it";
    return finish(CycleStatus::kNearGrazing, s.str());
  }
  return finish(CycleStatus::kOk, "");
}

}  // namespace

}  // namespace nsprc
