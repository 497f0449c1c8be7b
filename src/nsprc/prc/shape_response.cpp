#include "nsprc/prc/shape_response.h"

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "nsprc/prc/parameter_forcing.h"
#include "nsprc/sim/linear_flow.h"
#include "nsprc/sim/saltation.h"

namespace nsprc {
namespace {

// The augmented flow Y = [[Phi, u], [0, 1]] at one output time, kept until gamma_1(0) is known.
struct RawSample {
  double t;
  Matrix y;
  Vector field;  // F(gamma(t)) on the sample's side
  int event;
};

// The phase-zero condition c . gamma_1(0) = r: the perturbed cycle's phase-reference event
// happens at its phase zero. Crossing of g: grad g . gamma_1 = -dg/dp; liftoff from a wall:
// grad(n . F_free) . gamma_1 = -n . dF_free/dp.
void PhaseCondition(const Event& reference, ParameterForcing& forcing, Vector& c, double& r) {
  c = reference.normal;
  const Matrix shift =
      reference.kind == EventKind::kLiftoff
          ? forcing.LiftoffShift(reference.index, reference.before, reference.x.data())
      : reference.kind == EventKind::kSurfaceExit
          ? forcing.SlidingExitShift(reference.index, reference.direction, reference.before,
                                     reference.x.data())
          : forcing.SurfaceShift(reference.index, reference.before,
                                 reference.StateBefore().data());
  r = -shift(0, 0);
}

// The event whose condition places phase zero: the reference, or for a liftoff or sliding exit
// that a jump forced (at_jump) that jump, the instant's crossing: the perturbed cycle leaves
// where the jump's surface moved to, not where its push would vanish (off by the whole shift of
// the surface: gamma_1(0) 0.01 where it is 1).
const Event& PhaseSettingEvent(const Trajectory& tr, size_t reference) {
  const Event& event = tr.events[reference];
  if (!event.at_jump || (event.kind != EventKind::kLiftoff && event.kind != EventKind::kSurfaceExit)) {
    return event;
  }
  for (size_t e = reference; e-- > 0 && tr.events[e].t == event.t;) {
    const Event& jump = tr.events[e];
    // Not a reset: its guard is met before the jump of the state, not at phase zero.
    if (jump.kind == EventKind::kCrossing && !jump.IsReset() &&
        jump.field_after != jump.field_before) {
      return jump;
    }
  }
  return event;
}

}  // namespace

ShapeResponse ComputeShapeResponse(const HybridModel& model, const LimitCycle& cycle,
                                   const Iprc& iprc, int parameter,
                                   const SensitivityOptions& options) {
  options.Validate();
  if (!cycle.ok()) throw std::logic_error("ComputeShapeResponse needs a stable cycle");
  if (!iprc.ok()) throw std::logic_error("ComputeShapeResponse needs a complete iPRC");
  if (parameter < 0 || parameter >= model.num_parameters()) {
    throw std::logic_error("parameter index out of range: " + std::to_string(parameter));
  }
  const auto clock_start = std::chrono::steady_clock::now();
  const int n = model.num_states();
  const Trajectory& tr = cycle.trajectory;
  const double period = cycle.period;
  ParameterForcing forcing(model, {parameter});
  ActiveField& active = forcing.active();

  // dY/dt = [[A, B], [0, 0]] Y with A = P DF (the variational equation) and B = P dF/dp.
  Matrix a(n, n);
  LinearFlow flow(n + 1, n + 1, options.accuracy,
                  [&](const DiscreteState& d, const double* x, double* out) {
                    Eigen::Map<Matrix> coefficient(out, n + 1, n + 1);
                    coefficient.setZero();
                    active.Jacobian(d, x, a.data());
                    coefficient.topLeftCorner(n, n) = a;
                    coefficient.topRightCorner(n, 1) = forcing.FieldDerivative(d, x);
                  },
                  VariationalTolerances(model.spec(), options.accuracy, n + 1, n + 1));

  ShapeResponse result;
  result.parameter = parameter;
  std::vector<RawSample> raw;
  Vector x(n), field(n);
  Matrix y = Matrix::Identity(n + 1, n + 1);
  // Where phase zero slides along walls or a surface that p moves, the perturbed cycle starts on
  // the moved ones: the forced response starts at their offset, as a landing sets it (from 0,
  // the sliding forcing, which assumes it, and the periodicity contradicted each other).
  const Event& last = tr.events.back();
  const Vector start_offset = (forcing.WallOffset(last.after, last.x.data()) +
                               forcing.SurfaceOffset(last.after, last.x.data()))
                                  .col(0);
  y.topRightCorner(n, 1) = start_offset;
  for (size_t s = 0; s < tr.segments.size(); ++s) {
    const Segment& seg = tr.segments[s];
    std::vector<double> times;
    for (int i = 0; i < options.phases; ++i) {
      const double t = period * i / options.phases;
      if (t > seg.t_begin && t < seg.t_end) times.push_back(t);
    }
    if (s == 0) raw.push_back({0.0, y, tr.events.back().field_after, -1});
    result.status = flow.Integrate(tr, static_cast<int>(s), seg.t_begin, seg.t_end, y, times,
                                   [&](double t, const Matrix& value) {
                                     const int piece =
                                         tr.dense.FindPiece(t, seg.first_piece, seg.end_piece);
                                     tr.dense.Evaluate(piece, t, x.data());
                                     active.Field(seg.discrete, x.data(), field.data());
                                     raw.push_back({t, value, field, -1});
                                   });
    if (!result.ok()) {
      result.message = "shape response sweep stopped in " +
                       DescribeSegment(tr, static_cast<int>(s)) + " " + flow.message();
      result.counters = flow.counters();
      result.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
      return result;
    }
    const auto [first, end] = tr.EventsEnding(s);
    for (size_t e = first; e < end; ++e) {
      const Event& event = tr.events[e];
      raw.push_back({event.t, y, event.field_before, static_cast<int>(e)});
      Matrix jump = Matrix::Identity(n + 1, n + 1);
      jump.topLeftCorner(n, n) = SaltationMatrix(event);
      jump.topRightCorner(n, 1) = forcing.EventImpulse(event);
      y = jump * y;
      raw.push_back({event.t, y, event.field_after, static_cast<int>(e)});
    }
  }

  const Matrix monodromy = y.topLeftCorner(n, n);
  const Vector forced = y.topRightCorner(n, 1);
  const Vector& f0 = tr.events.back().field_after;
  result.dT_dp = -iprc.z0.dot(forced);
  result.dT_dp_scale = iprc.z0.norm() * forced.norm();

  // (I - M) gamma_1(0) = u(T) + T_1 F(x0), singular along F, completed by the phase condition.
  // A reset's guard is met before the reset: there c . gamma_1(T-) = r, with gamma_1(T-) =
  // Phi(T-) gamma_1(0) + u(T-) + T_1 F(T-) from the sample just before the jump.
  // Other events may follow the reference at its instant (another instance's reset).
  const size_t reference_index = PhaseReferenceIndex(model.spec(), tr);
  const Event& reference = tr.events[reference_index];
  Vector c;
  double r = 0.0;
  PhaseCondition(PhaseSettingEvent(tr, reference_index), forcing, c, r);
  Matrix condition_map = Matrix::Identity(n, n);
  Vector condition_offset = Vector::Zero(n);
  if (reference.IsReset()) {
    // The sample just before the reference's jump: the first of the two recorded at it.
    const RawSample& before = *std::find_if(raw.begin(), raw.end(), [&](const RawSample& sample) {
      return sample.event == static_cast<int>(reference_index);
    });
    condition_map = before.y.topLeftCorner(n, n);
    condition_offset = before.y.topRightCorner(n, 1) + result.dT_dp * before.field;
  }
  Matrix system(n + 1, n);
  Vector rhs(n + 1);
  system.topRows(n) = Matrix::Identity(n, n) - monodromy;
  // gamma_1(0) = gamma0 + start_offset, and gamma_1(T) = M gamma0 + u(T) + T_1 F.
  rhs.head(n) = forced - start_offset + result.dT_dp * f0;
  if (!reference.IsReset()) condition_offset = start_offset;
  system.row(n) = c.transpose() * condition_map;
  rhs[n] = r - c.dot(condition_offset);
  const Vector gamma0 = system.colPivHouseholderQr().solve(rhs);

  // gamma_1(t) = Phi(t) gamma_1(0) + u(t) + (T_1 / T) t F(t): F is carried by the variational
  // flow across every event, so the response to the forcing (T_1 / T) F is t F.
  Vector start(n + 1);
  start << gamma0, 1.0;
  double max_norm = 0.0;
  for (const RawSample& sample : raw) {
    Vector g = (sample.y * start).head(n);
    g += result.dT_dp / period * sample.t * sample.field;
    max_norm = std::max(max_norm, g.cwiseAbs().maxCoeff());
    result.samples.push_back({sample.t, g, sample.event});
  }
  const Vector gamma_end = result.samples.back().gamma1;
  const Vector gamma_start = result.samples.front().gamma1;  // gamma0 + start_offset
  // Scaled by gamma_1 or, where the shape hardly changes, by the forced response it balances.
  const double scale = std::max({max_norm, forced.cwiseAbs().maxCoeff(), 1e-300});
  result.periodicity_error = (gamma_end - gamma_start).cwiseAbs().maxCoeff() / scale;
  // Scaled by the sizes of the terms, not their product: a section along one state sees only
  // that component of gamma_1(0), which may itself be roundoff.
  const Vector gamma_at_condition = condition_map * gamma0 + condition_offset;
  const double phase_scale =
      c.cwiseAbs().sum() * gamma_at_condition.cwiseAbs().maxCoeff() + std::abs(r);
  result.phase_condition_error =
      std::abs(c.dot(gamma_at_condition) - r) / std::max(phase_scale, 1e-300);
  result.counters = flow.counters();
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return result;
}

}  // namespace nsprc
