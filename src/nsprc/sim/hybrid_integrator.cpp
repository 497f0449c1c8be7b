#include "nsprc/sim/hybrid_integrator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/sim/internal/cvode_solver.h"
#include "nsprc/sim/saltation.h"
#include "nsprc/sim/state_error.h"

namespace nsprc {
namespace {

bool AllFinite(const double* v, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

std::string At(double t) {
  std::ostringstream s;
  s.precision(12);
  s << "t = " << t;
  return s.str();
}

// How often SimulationOptions::stop_requested is asked: some milliseconds of a network's steps.
constexpr long kStepsBetweenStopChecks = 1024;

// Steps in a row shorter than Accuracy::MinStep before the run fails with step_too_small. After a
// restart at a fast time scale (tau = 1e-8 in a model whose run time is 10) a few such steps are
// needed before the order and the step grow; a run that crawls takes thousands.
constexpr int kMaxShortSteps = 100;

}  // namespace

// The frozen-discrete-state ODE CVODES sees: active field, its Jacobian, and the event functions
// (every surface g_k, then per wall: c_j while free, n . F_free while sliding).
class HybridIntegrator::System final : public OdeSystem {
 public:
  System(const HybridModel& model, ActiveField& active, const DiscreteState& discrete,
         const std::vector<int>& exit_slot)
      : model_(model), active_(active), discrete_(discrete), exit_slot_(exit_slot) {}

  int Rhs(double, const double* x, double* f) override {
    active_.Field(discrete_, x, f);
    if (AllFinite(f, model_.num_states())) return 0;
    ++non_finite_fields;
    return 1;  // recoverable: CVODES retries smaller
  }
  int Jacobian(double, const double* x, double* dfdx) override {
    active_.Jacobian(discrete_, x, dfdx);
    const int n = model_.num_states();
    return AllFinite(dfdx, n * n) ? 0 : 1;
  }
  int SensitivityRhs(double, const double* x, int ns, const double* const* s,
                     double* const* s_dot) override {
    const int n = model_.num_states();
    jacobian_.resize(n, n);
    active_.Jacobian(discrete_, x, jacobian_.data());
    for (int i = 0; i < ns; ++i) {
      Eigen::Map<Vector>(s_dot[i], n).noalias() = jacobian_ * Eigen::Map<const Vector>(s[i], n);
    }
    return jacobian_.allFinite() ? 0 : 1;
  }
  long non_finite_fields = 0;  // field evaluations CVODES was refused

  // The surfaces at x in the current discrete state if the last root check evaluated them there
  // (CVODES checks the roots at the end of each step, where the sides are checked next), or null.
  const double* SurfacesAt(const double* x) const {
    const int n = model_.num_states();
    if (last_x_.size() != static_cast<size_t>(n) || !(last_discrete_ == discrete_)) return nullptr;
    return std::equal(x, x + n, last_x_.begin()) ? last_g_.data() : nullptr;
  }

  int Roots(double, const double* x, double* g) override {
    const int n = model_.num_states(), ns = model_.num_surfaces();
    model_.Surfaces(discrete_, x, g);
    last_x_.assign(x, x + n);
    last_g_.assign(g, g + ns);
    last_discrete_ = discrete_;
    for (size_t k = 0; k < exit_slot_.size(); ++k) {
      if (exit_slot_[k] >= 0) g[exit_slot_[k]] = 1.0;
    }
    if (discrete_.SlidingOnSurface()) {
      const int k = discrete_.filippov;
      const ActiveField::FilippovSides& s = active_.Filippov(discrete_, x);
      g[k] = s.rate_minus;
      g[exit_slot_[k]] = s.rate_plus;
    }
    // A sliding wall's root is its push, the others' their constraint.
    active_.SlidingWallPushes(discrete_, x, g + ns);
    for (int j = 0; j < model_.num_walls(); ++j) {
      if (!discrete_.Sliding(j)) g[ns + j] = model_.Wall(j, discrete_, x);
    }
    return 0;
  }

 private:
  const HybridModel& model_;
  ActiveField& active_;
  const DiscreteState& discrete_;
  const std::vector<int>& exit_slot_;
  Matrix jacobian_;
  std::vector<double> last_x_, last_g_;
  DiscreteState last_discrete_;
};

HybridIntegrator::HybridIntegrator(const HybridModel& model, const SimulationOptions& options)
    : model_(model), options_(options), active_(model) {
  options_.Validate();
  const int n = model.num_states();
  x_.resize(n);
  work_.resize(n);
  work2_.resize(n);
  jacobian_.resize(n, n);
  trajectory_.dense = DenseOutput(n);
  num_roots_ = model.num_surfaces() + model.num_walls();
  exit_slot_.assign(model.num_surfaces(), -1);
  for (int k = 0; k < model.num_surfaces(); ++k) {
    if (model.spec().surfaces[k].filippov) exit_slot_[k] = num_roots_++;
  }
  system_ = std::make_unique<System>(model_, active_, discrete_, exit_slot_);
  const std::vector<double> atol = StateAbsoluteTolerances(model.spec(), options_.accuracy);
  atol_ = Eigen::Map<const Vector>(atol.data(), n);
  solver_ = std::make_unique<CvodeSolver>(n, num_roots_, options_.accuracy, *system_, atol);
  if (options_.max_step > 0) solver_->SetMaxStep(options_.max_step);
  if (options_.variational) {
    variational_ = Matrix::Identity(n, n);
    solver_->EnableSensitivities(n, variational_.data());
  }
}

HybridIntegrator::~HybridIntegrator() = default;

void HybridIntegrator::Start(double t0, const Vector& x0, double horizon) {
  if (x0.size() != model_.num_states()) {
    throw InputError("initial state has " + CountOf(x0.size(), "value") + ", model " +
                     QuoteInput(model_.name()) + " has " + CountOf(model_.num_states(), "state"));
  }
  DiscreteState d = model_.DiscreteAt(x0);
  SlideOnWallsInContact(d, x0);
  Start(t0, x0, d, horizon);
  ResolveStartSides();
}

void HybridIntegrator::StartOff(double t0, const Vector& x0, const Vector& reference,
                                const DiscreteState& discrete, double horizon) {
  const int n = model_.num_states();
  if (x0.size() != n || reference.size() != n) {
    throw InputError("initial state must have " + CountOf(n, "value"));
  }
  DiscreteState d = discrete;
  // In order: a nested surface reads the sides before it.
  for (int k = 0; k < model_.num_surfaces(); ++k) {
    const double g = model_.Surface(k, d, x0.data());
    const double g_reference = model_.Surface(k, discrete, reference.data());
    // Sliding, the side is the one it slides on: it ends only off the surface.
    const bool kept = d.filippov == k ? std::abs(g) <= std::abs(g_reference)
                                      : KeepsReferenceSide(d.side[k], g, g_reference);
    if (kept) continue;
    d.side[k] = g >= 0 ? 1 : -1;
    if (d.filippov == k) d.filippov = -1;  // off the surface: the flow comes back to it
  }
  const double contact = options_.accuracy.WallContactTolerance();
  for (int j = 0; j < model_.num_walls(); ++j) {
    const double c = model_.Wall(j, d, x0.data());
    if (std::abs(c) <= std::abs(model_.Wall(j, discrete, reference.data()))) continue;
    d.sliding[j] = std::abs(c) <= contact && active_.WallPush(j, d, x0.data()) < 0;
  }
  Start(t0, x0, d, horizon);
}

void HybridIntegrator::Start(double t0, const Vector& x0, const DiscreteState& discrete,
                             double horizon) {
  const int n = model_.num_states();
  if (x0.size() != n || !AllFinite(x0.data(), n)) {
    throw InputError("initial state must have " + CountOf(n, "finite value"));
  }
  const double contact = options_.accuracy.WallContactTolerance();
  for (int j = 0; j < model_.num_walls(); ++j) {
    const std::string& name = model_.spec().walls[j].name;
    const double c = model_.Wall(j, discrete, x0.data());
    // -inf is no violation to report: the wall's expression breaks down there (a division by 0).
    if (!std::isfinite(c)) {
      throw InputError("wall " + QuoteInput(name) + ": c is not finite at the initial state (" +
                       FormatNumber(c) + ")");
    }
    if (c < -contact) throw InputError("initial state violates hard wall " + QuoteInput(name));
  }
  for (int k = 0; k < model_.num_surfaces(); ++k) {
    const double g = model_.Surface(k, discrete, x0.data());
    if (!std::isfinite(g)) {
      throw InputError("surface " + QuoteInput(model_.spec().surfaces[k].name) +
                       ": g is not finite at the initial state (" + FormatNumber(g) + ")");
    }
  }
  t_ = t0;
  x_ = x0;
  discrete_ = discrete;
  horizon_ = horizon > 0 ? horizon : 1.0;
  steps_at_start_ = solver_->steps();
  min_step_ = options_.accuracy.MinStep(horizon_);
  short_steps_ = 0;
  non_finite_before_short_ = system_ ? system_->non_finite_fields : 0;
  status_ = SimulationStatus::kOk;
  message_.clear();
  new_events_ = 0;
  trajectory_ = Trajectory{};
  trajectory_.dense = DenseOutput(n);
  if (options_.variational) variational_ = Matrix::Identity(n, n);
  if (options_.recording == Recording::kFull) {
    trajectory_.times.push_back(t_);
    trajectory_.states.push_back(x_);
  }
  Restart();
}

// A start exactly on a surface (g = 0) takes the side the active field moves into. When the field
// is tangent there, the side stays as DiscreteAt chose (g >= 0) and CheckSides() settles it.
void HybridIntegrator::ResolveStartSides() {
  bool changed = false;
  for (int k = 0; k < model_.num_surfaces(); ++k) {
    if (model_.Surface(k, discrete_, x_.data()) != 0.0) continue;
    const double rate = RateAcross(k);
    if (rate < 0) {
      discrete_.side[k] = -1;
      changed = true;
    }
  }
  if (changed) {
    trajectory_.segments.clear();
    Restart();
  }
}

void HybridIntegrator::Restart() {
  solver_->Restart(t_, x_.data());
  if (options_.variational) solver_->RestartSensitivities(variational_.data());
  at_restart_ = true;
  RememberStepStart();
  solver_->SetRootDirections(RootDirections());
  OpenSegment();
}

std::vector<int> HybridIntegrator::RootDirections() const {
  const int ns = model_.num_surfaces();
  std::vector<int> directions(num_roots_, 0);
  for (int k = 0; k < ns; ++k) {
    directions[k] = -discrete_.side[k];  // only sign changes that leave the current side
  }
  if (discrete_.SlidingOnSurface()) {  // n.F- falls to 0, n.F+ rises to 0
    directions[discrete_.filippov] = -1;
    directions[exit_slot_[discrete_.filippov]] = +1;
  }
  for (int j = 0; j < model_.num_walls(); ++j) {
    directions[ns + j] = discrete_.Sliding(j) ? +1 : -1;  // liftoff: push rises; landing: c falls
  }
  return directions;
}

void HybridIntegrator::OpenSegment() {
  if (options_.recording != Recording::kFull) return;
  Segment s;
  s.t_begin = t_;
  s.t_end = t_;
  s.discrete = discrete_;
  s.first_piece = s.end_piece = trajectory_.dense.num_pieces();
  s.first_event = static_cast<int>(trajectory_.events.size());
  trajectory_.segments.push_back(std::move(s));
}

void HybridIntegrator::CloseSegment() {
  if (options_.recording != Recording::kFull || trajectory_.segments.empty()) return;
  Segment& s = trajectory_.segments.back();
  s.t_end = t_;
  s.end_piece = trajectory_.dense.num_pieces();
}

void HybridIntegrator::RecordStep(double t_previous) {
  if (options_.recording != Recording::kFull) return;
  const int n = model_.num_states();
  const int q = solver_->LastOrder();
  taylor_.resize(static_cast<size_t>(q + 1) * n);
  double factorial = 1.0;
  for (int k = 0; k <= q; ++k) {
    if (k > 0) factorial *= k;
    solver_->Derivative(t_, k, taylor_.data() + static_cast<size_t>(k) * n);
    for (int i = 0; i < n; ++i) taylor_[static_cast<size_t>(k) * n + i] /= factorial;
  }
  trajectory_.dense.Append(t_previous, t_, q, taylor_.data());
  trajectory_.times.push_back(t_);
  trajectory_.states.push_back(x_);
  CloseSegment();
}

HybridIntegrator::Progress HybridIntegrator::Advance(double t_stop) {
  new_events_ = 0;
  if (status_ != SimulationStatus::kOk) return Progress::kFailed;
  const int n = model_.num_states();
  while (true) {
    if (t_ >= t_stop) return Progress::kReached;
    const double t_previous = t_;
    const auto step = solver_->Step(t_stop);
    if (step.outcome == CvodeSolver::Outcome::kFailure) {
      const int flag = step.flag;
      const std::string what = solver_->Describe(flag) + " at " + At(solver_->CurrentTime());
      if (CvodeSolver::IsCallbackFailure(flag)) {
        Fail(SimulationStatus::kNonFinite, "the vector field became non-finite: " + what);
      } else if (CvodeSolver::IsStepSizeFailure(flag)) {
        Fail(SimulationStatus::kStepTooSmall, "step size too small: " + what);
      } else if (CvodeSolver::IsTooMuchWork(flag)) {
        Fail(SimulationStatus::kTooManySteps, "too much work: " + what);
      } else {
        Fail(SimulationStatus::kSolverFailure, "integration failed: " + what);
      }
      return Progress::kFailed;
    }
    t_ = step.t;
    at_restart_ = false;
    x_ = Eigen::Map<const Vector>(solver_->state(), n);
    if (!AllFinite(x_.data(), n)) {
      Fail(SimulationStatus::kNonFinite, "the state became non-finite at " + At(t_));
      return Progress::kFailed;
    }
    // The step went beyond a wall and back: it ends where the state reached the wall.
    const MissedLanding missed = step.outcome == CvodeSolver::Outcome::kRoot
                                     ? MissedLanding()
                                     : FindMissedLanding(t_previous);
    if (missed.wall >= 0) {
      t_ = missed.t;
      solver_->Derivative(t_, 0, x_.data());
    }
    RecordStep(t_previous);
    if (missed.wall >= 0) {
      LoadVariational();
      const int first_new = static_cast<int>(trajectory_.events.size());
      if (!ApplyEvent(EventKind::kLanding, missed.wall, -1) || !CloseInstant(first_new)) {
        return Progress::kFailed;
      }
      return Progress::kEvent;
    }
    if (t_ - t_previous >= min_step_) {
      short_steps_ = 0;
      non_finite_before_short_ = system_->non_finite_fields;
    } else if (++short_steps_ > kMaxShortSteps) {
      // Crawling towards where the field is undefined (sqrt of a negative, say), or a singularity.
      if (system_->non_finite_fields > non_finite_before_short_) {
        Fail(SimulationStatus::kNonFinite,
             "the vector field became non-finite just past " + At(t_) + " (the steps shrank to " +
                 FormatNumber(t_ - t_previous) + " approaching it)");
      } else {
        Fail(SimulationStatus::kStepTooSmall,
             "step size too small: " + std::to_string(short_steps_) +
                 " steps in a row shorter than " + FormatNumber(min_step_) + " at " + At(t_));
      }
      return Progress::kFailed;
    }
    const long steps = solver_->steps() - steps_at_start_;
    if (options_.stop_requested && steps % kStepsBetweenStopChecks == 0 &&
        options_.stop_requested()) {
      Fail(SimulationStatus::kInterrupted, "interrupted at " + At(t_));
      return Progress::kFailed;
    }
    if (steps > options_.max_steps) {
      Fail(SimulationStatus::kTooManySteps,
           "more than " + std::to_string(options_.max_steps) + " steps at " + At(t_));
      return Progress::kFailed;
    }
    if (step.outcome == CvodeSolver::Outcome::kRoot) {
      if (!HandleRoots()) return Progress::kFailed;
      if (new_events_ > 0) return Progress::kEvent;
      continue;
    }
    if (!CheckSides()) return Progress::kFailed;
    if (new_events_ > 0) return Progress::kEvent;
    if (step.outcome == CvodeSolver::Outcome::kStop) return Progress::kReached;
  }
}

Event HybridIntegrator::BeginEvent(EventKind kind, int index, int direction) {
  const int n = model_.num_states();
  Event e;
  e.t = t_;
  e.kind = kind;
  e.index = index;
  e.direction = direction;
  e.before = discrete_;
  e.field_before.resize(n);
  // After a jump at this instant that ends sliding, the field is already the free one (the
  // jump's saltation carries the change, not a marker's or kink's after it).
  active_.Field(kind == EventKind::kCrossing ? SlidingTheJumpLeaves(discrete_) : discrete_,
                x_.data(), e.field_before.data());
  e.normal.resize(n);
  if (kind == EventKind::kCrossing) {
    model_.SurfaceGradient(index, discrete_, x_.data(), e.normal.data());
  } else if (kind == EventKind::kLanding) {
    model_.WallGradient(index, discrete_, x_.data(), e.normal.data());
  } else if (kind == EventKind::kSurfaceExit) {
    // Exit function n . F_side, n constant: grad = DF_side^T n, the side the state leaves into.
    const Vector surface_normal = active_.Filippov(discrete_, x_.data()).normal;
    DiscreteState side = discrete_;
    side.filippov = -1;
    side.side[index] = static_cast<int8_t>(direction);
    Matrix jac(n, n);
    model_.FreeJacobian(side, x_.data(), jac.data());
    e.normal = jac.transpose() * surface_normal;
  } else {
    // Liftoff function h = n . F_free, n constant: grad h = DF_free^T n.
    const Vector wall_normal = active_.WallNormal(index, discrete_, x_.data());
    Matrix jac(n, n);
    model_.FreeJacobian(discrete_, x_.data(), jac.data());
    e.normal = jac.transpose() * wall_normal;
  }
  return e;
}

// Uncertainty of n . F: sum_i |n_i| (rtol |F_i| + sum_k |DF_ik| (rtol |x_k| + atol_k)), the error
// of the field itself and the error propagated from the state. Unit-consistent: every term has the
// units of the event function per unit time.
bool HybridIntegrator::IsGrazing(const Vector& normal, const Vector& field, const DiscreteState& d,
                                 bool free, double margin) {
  const Accuracy& a = options_.accuracy;
  if (free) {
    model_.FreeJacobian(d, x_.data(), jacobian_.data());
  } else {
    active_.Jacobian(d, x_.data(), jacobian_.data());
  }
  const Vector state_error = StateError(x_, a.rtol, atol_);
  const Vector field_error =
      a.rtol * field.cwiseAbs() + jacobian_.cwiseAbs() * state_error;
  const double uncertainty = normal.cwiseAbs().dot(field_error);
  return std::abs(normal.dot(field)) <= margin * uncertainty;
}

bool HybridIntegrator::ApplyEvent(EventKind kind, int index, int direction) {
  const int n = model_.num_states();
  Event e = BeginEvent(kind, index, direction);
  const auto& spec = model_.spec();
  if (kind == EventKind::kCrossing && spec.surfaces[index].IsResetGuard(direction)) {
    return ApplyReset(std::move(e));
  }
  if (kind == EventKind::kCrossing) {
    discrete_.side[index] = static_cast<int8_t>(direction);
  } else if (kind == EventKind::kLanding) {
    // Project onto the wall (exact for an affine c) and slide if the free field pushes into it.
    ProjectAlong(e.normal, model_.Wall(index, discrete_, x_.data()));
    e.x = x_;
    model_.FreeField(discrete_, x_.data(), work_.data());
    if (IsGrazing(e.normal, work_, discrete_, /*free=*/true, options_.accuracy.LandingMargin())) {
      return Fail(SimulationStatus::kGrazing, "grazing contact with hard wall '" +
                                                  spec.walls[index].name + "' at " + At(t_));
    }
    discrete_.sliding[index] = 1;
    if (options_.recording == Recording::kFull) trajectory_.states.back() = x_;
  } else if (kind == EventKind::kSurfaceExit) {
    if (IsGrazing(e.normal, e.field_before, discrete_, false, options_.accuracy.GrazingMargin())) {
      return Fail(SimulationStatus::kGrazing, "grazing exit from sliding along surface '" +
                                                  spec.surfaces[index].name + "' at " + At(t_));
    }
    discrete_.filippov = -1;
    discrete_.side[index] = static_cast<int8_t>(direction);
  } else {
    discrete_.sliding[index] = 0;
  }
  e.x = x_;
  e.after = discrete_;
  e.field_after.resize(n);
  // A jump that ends sliding goes on with the free field (EndSlidingTheJumpsEnd leaves the wall
  // or surface once the instant's events are in).
  active_.Field(kind == EventKind::kCrossing ? SlidingTheJumpLeaves(discrete_) : discrete_,
                x_.data(), e.field_after.data());

  if (kind == EventKind::kCrossing && spec.surfaces[index].kind == SurfaceKind::kJump) {
    const double after = e.normal.dot(e.field_after);
    const double margin = options_.accuracy.GrazingMargin();
    if (IsGrazing(e.normal, e.field_before, e.before, false, margin) ||
        IsGrazing(e.normal, e.field_after, e.after, false, margin)) {
      return Fail(SimulationStatus::kGrazing,
                  "grazing crossing of surface '" + spec.surfaces[index].name + "' at " + At(t_));
    }
    if (after * direction < 0) {
      if (spec.surfaces[index].filippov) return StartSurfaceSliding(std::move(e));
      return Fail(SimulationStatus::kSurfaceSliding,
                  "the field points back into surface '" + spec.surfaces[index].name +
                      "' from both sides at " + At(t_) +
                      " (sliding along it needs an affine surface, see docs/model-files.md)");
    }
  }
  trajectory_.events.push_back(std::move(e));
  ++new_events_;
  return CheckChattering();
}

void HybridIntegrator::ProjectAlong(const Vector& normal, double value) {
  const double norm2 = normal.squaredNorm();
  if (norm2 > 0) x_ -= (value / norm2) * normal;
}

bool HybridIntegrator::StartSurfaceSliding(Event e) {
  const int n = model_.num_states();
  const std::string& name = model_.spec().surfaces[e.index].name;
  if (e.before.SlidingOnSurface() || e.before.AnySliding()) {
    return Fail(SimulationStatus::kSurfaceSliding,
                "sliding along surface '" + name + "' while already sliding along " +
                    (e.before.SlidingOnSurface()
                         ? "surface '" + model_.spec().surfaces[e.before.filippov].name + "'"
                         : std::string("a hard wall")) +
                    " at " + At(t_) + " (sliding on an intersection is not supported)");
  }
  // Onto the surface (exact for an affine g); the side stays the one the state came from.
  ProjectAlong(e.normal, model_.Surface(e.index, e.before, x_.data()));
  if (options_.recording == Recording::kFull) trajectory_.states.back() = x_;
  discrete_ = e.before;
  discrete_.filippov = e.index;
  e.kind = EventKind::kSurfaceEntry;
  e.x = x_;
  e.after = discrete_;
  e.field_after.resize(n);
  active_.Field(discrete_, x_.data(), e.field_after.data());
  trajectory_.events.push_back(std::move(e));
  ++new_events_;
  return CheckChattering();
}

bool HybridIntegrator::ApplyReset(Event e) {
  const int n = model_.num_states();
  const std::string& guard = model_.spec().surfaces[e.index].name;
  // Before the grazing check: shrinking bounces end in impacts too slow to locate.
  if (ResetsPileUp(e.index)) {
    return Fail(SimulationStatus::kZeno, "Zeno: the resets at guard " + QuoteInput(guard) +
                                             " come at ever shorter intervals up to " + At(t_));
  }
  if (IsGrazing(e.normal, e.field_before, e.before, false, options_.accuracy.GrazingMargin())) {
    return Fail(SimulationStatus::kGrazing, "grazing guard " + QuoteInput(guard) + " at " + At(t_));
  }
  e.x_before = x_;
  e.reset_jacobian.resize(n, n);
  model_.Reset(e.index, discrete_, x_.data(), work_.data());
  if (!AllFinite(work_.data(), n)) {
    return Fail(SimulationStatus::kBadReset, "the reset at guard " + QuoteInput(guard) +
                                                 " gave a non-finite state at " + At(t_));
  }
  model_.ResetJacobian(e.index, discrete_, x_.data(), e.reset_jacobian.data());
  x_ = work_;
  const double contact = options_.accuracy.WallContactTolerance();
  for (int j = 0; j < model_.num_walls(); ++j) {
    if (model_.Wall(j, discrete_, x_.data()) < -contact) {
      return Fail(SimulationStatus::kBadReset,
                  "the reset at guard " + QuoteInput(guard) + " puts the state behind hard wall " +
                      QuoteInput(model_.spec().walls[j].name) + " at " + At(t_));
    }
  }
  // A state left on the guard takes the side it moves into: moving on across it (an impact that
  // only slows the fall), it is past the guard and cannot fire it again at once.
  DiscreteAfterReset(e.index, e.x_before, e.before);
  // Left on its guard with no motion across it (an impact of restitution zero): whether, and
  // when, it crosses the guard again is below the integrator's resolution.
  if (NearSurface(e.index, model_.Surface(e.index, discrete_, x_.data()),
                  options_.accuracy.OnSurfaceMargin())) {
    model_.SurfaceGradient(e.index, discrete_, x_.data(), work2_.data());
    active_.Field(discrete_, x_.data(), work_.data());
    const Vector normal = work2_, field = work_;
    if (IsGrazing(normal, field, discrete_, false, options_.accuracy.GrazingMargin())) {
      return Fail(SimulationStatus::kGrazing,
                  "the reset at guard '" + guard + "' leaves the state on the guard, tangent to "
                  "it, at " + At(t_) + " (a restitution of zero?): its motion after is undefined");
    }
  }
  e.x = x_;
  e.after = discrete_;
  e.field_after.resize(n);
  active_.Field(discrete_, x_.data(), e.field_after.data());
  if (options_.recording == Recording::kFull) {  // a second point at t: plots show the jump
    trajectory_.times.push_back(t_);
    trajectory_.states.push_back(x_);
  }
  trajectory_.events.push_back(std::move(e));
  ++new_events_;
  if (!CheckChattering()) return false;
  // Another guard the flow has reached by now (CVODES may report one of two equal roots), or
  // within its resolution and moving onto it (two instances in step: their guards differ by
  // rounding), and that this reset did not move, fires at this instant too, after this one.
  const Event& done = trajectory_.events.back();
  for (int k = 0; k < model_.num_surfaces(); ++k) {
    const SurfaceInfo& other = model_.spec().surfaces[k];
    if (k == done.index || other.kind != SurfaceKind::kReset ||
        discrete_.side[k] != -other.direction) {
      continue;
    }
    const double g = model_.Surface(k, discrete_, x_.data());
    if (g != model_.Surface(k, done.before, done.x_before.data())) continue;
    if (g * other.direction < 0) {
      if (!NearSurface(k, g, options_.accuracy.OnSurfaceMargin())) continue;
      if (!(RateAcross(k) * other.direction > 0)) continue;
    }
    const int fired = done.index;
    if (!Commute(fired, k)) return SimultaneousResets(fired, k);
    return ApplyEvent(EventKind::kCrossing, k, other.direction);
  }
  return true;
}

// Two resets at one instant whose order does not matter: those of two instances of a network,
// each reading and setting only its own states.
bool HybridIntegrator::Commute(int guard, int other) const {
  const auto instance = [&](int k) {
    const std::string& name = model_.spec().surfaces[k].name;
    return name.substr(0, name.find('.'));
  };
  return model_.network() != nullptr && instance(guard) != instance(other);
}

// The last kZenoResets resets at this guard (this one included) came at intervals each shorter
// than the one before, the last below kZenoInterval x the horizon: they accumulate (Zeno).
bool HybridIntegrator::ResetsPileUp(int guard) const {
  constexpr int kZenoResets = 6;
  constexpr double kZenoInterval = 1e-6;
  constexpr size_t kLookBack = 1000;  // events
  std::vector<double> times{t_};
  const auto& events = trajectory_.events;
  for (size_t e = events.size(); e-- > 0 && events.size() - e <= kLookBack;) {
    if (events[e].IsReset() && events[e].index == guard) times.push_back(events[e].t);
    if (static_cast<int>(times.size()) == kZenoResets) break;
  }
  if (static_cast<int>(times.size()) < kZenoResets) return false;
  for (size_t i = 1; i + 1 < times.size(); ++i) {  // times run backwards
    if (!(times[i - 1] - times[i] < times[i] - times[i + 1])) return false;
  }
  return times[0] - times[1] < kZenoInterval * horizon_;
}

// dg_k/dt = grad g_k . F at the current state, in the current discrete state.
double HybridIntegrator::RateAcross(int k) {
  model_.SurfaceGradient(k, discrete_, x_.data(), work2_.data());
  active_.Field(discrete_, x_.data(), work_.data());
  return work2_.dot(work_);
}

// Within the state's error of g = 0: |g| <= |grad g| . (rtol |x| + atol), with a margin.
bool HybridIntegrator::NearSurface(int k, double g, double margin) {
  const Accuracy& a = options_.accuracy;
  model_.SurfaceGradient(k, discrete_, x_.data(), work2_.data());
  return std::abs(g) <= margin * ErrorAcross(work2_, x_, a.rtol, atol_);
}

void HybridIntegrator::DiscreteAfterReset(int guard, const Vector& x_before,
                                          const DiscreteState& before) {
  const int ns = model_.num_surfaces();
  std::vector<double> g(ns);
  // Another reset's guard that the reset left where it was keeps its side: the flow decides it
  // (another instance's guard reached at this instant is still to fire). Every other surface
  // takes its side from g, or on it from the field, below.
  std::vector<bool> untouched(ns);
  for (int k = 0; k < ns; ++k) {  // in order: a nested surface reads the sides before it
    g[k] = model_.Surface(k, discrete_, x_.data());
    untouched[k] = k != guard && model_.spec().surfaces[k].kind == SurfaceKind::kReset &&
                   g[k] == model_.Surface(k, before, x_before.data());
    discrete_.side[k] = untouched[k] ? before.side[k] : (g[k] >= 0 ? 1 : -1);
  }
  // Sliding along a switching surface ends where the reset puts the state off it (it went on
  // with the sliding field, y' = 0 far below the surface: a period of 2.5 for 1.5).
  if (discrete_.SlidingOnSurface() &&
      !NearSurface(discrete_.filippov, g[discrete_.filippov], options_.accuracy.OnSurfaceMargin())) {
    discrete_.filippov = -1;
  }
  SlideOnWallsInContact(discrete_, x_);
  // A reset often lands on a surface (an impact keeps the position on its guard): the side is
  // the one the field moves into.
  for (int k = 0; k < ns; ++k) {
    if (untouched[k] || !NearSurface(k, g[k], options_.accuracy.OnSurfaceMargin())) continue;
    const double rate = RateAcross(k);
    if (rate != 0) discrete_.side[k] = rate > 0 ? 1 : -1;
  }
}

void HybridIntegrator::SlideOnWallsInContact(DiscreteState& d, const Vector& x) {
  const double contact = options_.accuracy.WallContactTolerance();
  for (int j = 0; j < model_.num_walls(); ++j) {
    const double c = model_.Wall(j, d, x.data());
    d.sliding[j] = std::abs(c) <= contact && active_.WallPush(j, d, x.data()) < 0;
  }
}

bool HybridIntegrator::HandleRoots() {
  const std::vector<int> found = solver_->RootsFound();
  const int ns = model_.num_surfaces();
  const int first_new = static_cast<int>(trajectory_.events.size());
  LoadVariational();
  // A reset comes after the other events of its instant (it sets every side anew), and only one.
  int reset = -1;
  for (int i = 0; i < static_cast<int>(found.size()); ++i) {
    if (found[i] == 0) continue;
    bool ok = true;
    if (i < ns && discrete_.filippov == i) {
      ok = ApplyEvent(EventKind::kSurfaceExit, i, -1);  // n.F- fell to 0: into g < 0
    } else if (i >= ns + model_.num_walls()) {
      const int k = static_cast<int>(std::find(exit_slot_.begin(), exit_slot_.end(), i) -
                                     exit_slot_.begin());
      if (discrete_.filippov == k) ok = ApplyEvent(EventKind::kSurfaceExit, k, +1);
    } else if (i < ns && model_.spec().surfaces[i].IsResetGuard(found[i])) {
      if (reset >= 0 && !Commute(reset, i)) return SimultaneousResets(reset, i);
      if (reset < 0) reset = i;  // a second that commutes fires after it (ApplyReset)
    } else if (i < ns) {
      ok = ApplyEvent(EventKind::kCrossing, i, found[i] > 0 ? +1 : -1);
    } else {
      const int j = i - ns;
      ok = discrete_.Sliding(j) ? ApplyEvent(EventKind::kLiftoff, j, +1)
                                : ApplyEvent(EventKind::kLanding, j, -1);
    }
    if (!ok) return false;
  }
  if (reset >= 0 && !ApplyEvent(EventKind::kCrossing, reset, found[reset])) return false;
  // Restart even at a marker: continuing CVODES past a located root that stays near zero can
  // fail its root check ("root found at and very near t").
  return CloseInstant(first_new);
}

bool HybridIntegrator::CloseInstant(int first_new) {
  if (!EndSlidingTheJumpsEnd(first_new)) return false;
  JumpVariational(first_new);
  if (new_events_ > 0) Restart();
  return true;
}

namespace {

// The end of [a, b], with holds(a) and not holds(b), where `holds` stops holding: halved until
// the halves are adjacent doubles (a step's span in some 60 halvings). Returns the first end
// where it does not hold.
template <class Holds>
double Bisect(double a, double b, const Holds& holds) {
  while (true) {
    const double m = 0.5 * (a + b);
    if (m <= a || m >= b) return b;
    (holds(m) ? a : b) = m;
  }
}

}  // namespace

// A near-tangent approach can take the state beyond a wall and back within one step, and CVODES,
// which compares c at the step's ends, sees no landing (square-walls with a = 1e-5 went 1.6e-5
// beyond a wall and came back: three landings in four missed, and a cycle of three turns taken
// for one). Only a wall nearer the step's ends than twice the way the state moved can have been
// reached in between (the way is the chord, nearly: a step is short against the path's
// curvature); there c falling at the step's start and rising at its end brackets a minimum, and
// where c is below the contact tolerance at the minimum, the state landed at the first zero
// before it. Found on the step's interpolant by bisection (each halving one CVodeGetDky).
HybridIntegrator::MissedLanding HybridIntegrator::FindMissedLanding(double t_previous) {
  MissedLanding first;
  const int walls = model_.num_walls();
  if (walls == 0) return first;
  const double moved = (x_ - step_start_x_).norm();
  bool slopes = false;  // work_, work2_: dx/dt at the step's start and end
  for (int j = 0; j < walls; ++j) {
    const double c_start = step_start_c_[j];
    step_start_c_[j] = model_.Wall(j, discrete_, x_.data());  // the next step's start
    if (discrete_.Sliding(j) || !(t_ > t_previous) ||
        !(std::min(c_start, step_start_c_[j]) < 2 * moved)) {
      continue;
    }
    if (!slopes) {
      work_.resize(x_.size());
      work2_.resize(x_.size());
      solver_->Derivative(t_previous, 1, work_.data());
      solver_->Derivative(t_, 1, work2_.data());
      slopes = true;
    }
    const Vector& normal = active_.WallNormal(j, discrete_, x_.data());
    if (!(normal.dot(work_) < 0 && normal.dot(work2_) > 0)) continue;
    Vector x(x_.size());
    const auto falling = [&](double t) {  // c' < 0
      solver_->Derivative(t, 1, x.data());
      return normal.dot(x) < 0;
    };
    const auto clear = [&](double t) {  // c > 0
      solver_->Derivative(t, 0, x.data());
      return model_.Wall(j, discrete_, x.data()) > 0;
    };
    const double lowest = Bisect(t_previous, t_, falling);
    solver_->Derivative(lowest, 0, x.data());
    if (!(model_.Wall(j, discrete_, x.data()) < -options_.accuracy.WallContactTolerance())) continue;
    const double beyond = Bisect(t_previous, lowest, clear);  // c < 0 there, within an ulp of 0
    if (first.wall < 0 || beyond < first.t) first = {j, beyond};
  }
  step_start_x_ = x_;  // a landing found restarts, which sets both anew
  return first;
}

void HybridIntegrator::RememberStepStart() {
  const int walls = model_.num_walls();
  if (walls == 0) return;
  step_start_x_ = x_;
  step_start_c_.resize(walls);
  for (int j = 0; j < walls; ++j) step_start_c_[j] = model_.Wall(j, discrete_, x_.data());
}

// CVODES cannot see a sign change of a surface that was exactly zero at a restart (it deactivates
// such roots); a mismatch between side and sign found after a step is resolved here, at the step.
bool HybridIntegrator::CheckSides() {
  const int first_new = static_cast<int>(trajectory_.events.size());
  bool loaded = false;
  // The root check's values while they are the state's and the discrete state's.
  const double* evaluated = system_->SurfacesAt(x_.data());
  for (int k = 0; k < model_.num_surfaces(); ++k) {
    if (discrete_.filippov == k) continue;
    const double g = evaluated ? evaluated[k] : model_.Surface(k, discrete_, x_.data());
    const int sign = g > 0 ? 1 : (g < 0 ? -1 : discrete_.side[k]);
    if (sign == discrete_.side[k]) continue;
    // Just after sliding along it ended, or on a reset's guard (a start just after an impact),
    // g is rounding: the side is decided when it grows, and a reset fires only when crossed.
    const auto& events = trajectory_.events;
    const bool exited = !events.empty() && events.back().kind == EventKind::kSurfaceExit &&
                        events.back().index == k;
    if ((exited || model_.spec().surfaces[k].kind == SurfaceKind::kReset) &&
        NearSurface(k, g, options_.accuracy.GrazingMargin())) {
      continue;
    }
    if (!loaded) LoadVariational();
    loaded = true;
    if (!ApplyEvent(EventKind::kCrossing, k, sign)) return false;
    evaluated = system_->SurfacesAt(x_.data());  // null: the event changed the discrete state
  }
  return CloseInstant(first_new);
}

// The discrete state with the sliding ended that the field in `d` no longer supports: a wall
// that stops pushing lifts off; a surface whose fields no longer both point into it is left into
// the side they point to (both away: left as it is, for EndSlidingTheJumpsEnd to refuse).
DiscreteState HybridIntegrator::SlidingTheJumpLeaves(const DiscreteState& d) {
  DiscreteState left = d;
  for (int j = 0; j < model_.num_walls(); ++j) {
    if (d.Sliding(j) && active_.WallPush(j, d, x_.data()) > 0) left.sliding[j] = 0;
  }
  if (d.SlidingOnSurface()) {
    const ActiveField::FilippovSides& sides = active_.Filippov(d, x_.data());
    const bool down = sides.rate_minus < 0, up = sides.rate_plus > 0;
    if (down != up) {
      left.side[d.filippov] = static_cast<int8_t>(down ? -1 : +1);
      left.filippov = -1;
    }
  }
  return left;
}

// A jump in the field (the events from first_new on, at this instant) can end sliding at once
// (SlidingTheJumpLeaves). The field is then the free one from this instant, so the jump's own
// event takes it as its field after (its saltation matrix carries the whole change; the
// liftoff's and the exit's are the identity, with no projection in the adjoint: at_jump).
bool HybridIntegrator::EndSlidingTheJumpsEnd(int first_new) {
  const int jumps_end = static_cast<int>(trajectory_.events.size());
  if (jumps_end == first_new) return true;
  const DiscreteState left = SlidingTheJumpLeaves(discrete_);
  for (int j = 0; j < model_.num_walls(); ++j) {
    if (discrete_.Sliding(j) && !left.Sliding(j)) {
      if (!ApplyEvent(EventKind::kLiftoff, j, +1)) return false;
      trajectory_.events.back().at_jump = true;
    }
  }
  if (discrete_.SlidingOnSurface()) {
    const int k = discrete_.filippov;
    if (left.SlidingOnSurface()) {
      const ActiveField::FilippovSides& sides = active_.Filippov(discrete_, x_.data());
      if (sides.rate_minus < 0 && sides.rate_plus > 0) {
        return Fail(SimulationStatus::kSurfaceSliding,
                    "the fields on both sides of surface '" + model_.spec().surfaces[k].name +
                        "' point away from it after a jump at " + At(t_) +
                        ": which side the state leaves into is undefined");
      }
    } else {
      Event e = BeginEvent(EventKind::kSurfaceExit, k, left.side[k]);
      discrete_.filippov = -1;
      discrete_.side[k] = left.side[k];
      e.x = x_;
      e.after = discrete_;
      e.at_jump = true;
      trajectory_.events.push_back(std::move(e));
      ++new_events_;
      if (!CheckChattering()) return false;
    }
  }
  // No state between the jump and the end of sliding: the field is the free one on both sides
  // of the liftoff or exit, and the jump's field after. The variation leaves what was slid along
  // at the instant's first event, so only that one projects the adjoint (a marker recorded after
  // the jump used to project it before the jump's saltation: z . F off by 0.4).
  std::vector<Event>& events = trajectory_.events;
  if (static_cast<int>(events.size()) > jumps_end) {
    for (size_t e = first_new + 1; e < events.size(); ++e) events[e].at_jump = true;
    Vector& free = events[jumps_end - 1].field_after;
    active_.Field(discrete_, x_.data(), free.data());
    for (size_t e = jumps_end; e < events.size(); ++e) events[e].field_before = events[e].field_after = free;
  }
  return true;
}

void HybridIntegrator::LoadVariational() {
  if (options_.variational && !at_restart_) solver_->Sensitivities(t_, variational_.data());
}

void HybridIntegrator::JumpVariational(int first_new_event) {
  if (!options_.variational) return;
  for (size_t e = first_new_event; e < trajectory_.events.size(); ++e) {
    variational_ = SaltationMatrix(trajectory_.events[e]) * variational_;
  }
}

Matrix HybridIntegrator::Variational() const {
  if (!options_.variational) return Matrix();
  if (at_restart_) return variational_;
  Matrix u(variational_.rows(), variational_.cols());
  solver_->Sensitivities(t_, u.data());
  return u;
}

bool HybridIntegrator::CheckChattering() {
  const auto& events = trajectory_.events;
  const int k = options_.chatter_events;
  if (static_cast<int>(events.size()) < k) return true;
  const double span = events.back().t - events[events.size() - k].t;
  if (span > options_.chatter_window * horizon_) return true;
  bool resets = false;
  for (size_t e = events.size() - k; e < events.size(); ++e) resets = resets || events[e].IsReset();
  std::ostringstream s;
  s << (resets ? "Zeno: " : "chattering: ") << k << " events within " << span
    << UnitSuffix(model_.spec().time_unit) << " up to " << At(t_);
  return Fail(resets ? SimulationStatus::kZeno : SimulationStatus::kChattering, s.str());
}

// Two resets at one instant that do not commute: which comes first is undefined.
bool HybridIntegrator::SimultaneousResets(int first, int second) {
  return Fail(SimulationStatus::kBadReset,
              "the resets at guards '" + model_.spec().surfaces[first].name + "' and '" +
                  model_.spec().surfaces[second].name + "' fire at the same instant (" + At(t_) +
                  "): their order is undefined; make them one reset");
}

bool HybridIntegrator::Fail(SimulationStatus status, std::string message) {
  status_ = status;
  message_ = std::move(message);
  return false;
}

Trajectory HybridIntegrator::TakeTrajectory() { return std::move(trajectory_); }

SimulationResult HybridIntegrator::TakeResult(double t_begin) {
  SimulationResult result;
  result.status = status_;
  result.message = message_;
  result.t_begin = t_begin;
  result.t_end = t_;
  result.final_state = x_;
  result.final_discrete = discrete_;
  result.counters = counters();
  result.variational = Variational();
  result.trajectory = TakeTrajectory();
  return result;
}

SimulationCounters HybridIntegrator::counters() const {
  SimulationCounters out = solver_->counters();
  out.events = static_cast<long>(trajectory_.events.size());
  return out;
}

}  // namespace nsprc
