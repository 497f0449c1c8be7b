#include "nsprc/orbit/monodromy.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>

#include "nsprc/model/active_field.h"
#include "nsprc/sim/linear_flow.h"
#include "nsprc/sim/saltation.h"

namespace nsprc {
namespace {

// The matrices here are n x n with n the number of states, a handful. Up to kPadded states they
// are held zero-padded in fixed-size matrices, whose unrolled products are several times faster
// than dynamic ones; the padding stays zero through every step and exp keeps it the identity.
// Two sizes: one joint (sns-hip has 7 states) and two (a network of two, 14).
constexpr int kPadded = 8;
using PaddedMatrix = Eigen::Matrix<double, kPadded, kPadded>;
constexpr int kPadded2 = 16;
using PaddedMatrix2 = Eigen::Matrix<double, kPadded2, kPadded2>;

// Coefficient-based: no blocking or packing overhead at this size.
template <class M>
void Multiply(const M& a, const M& b, M& out) {
  out.noalias() = a.lazyProduct(b);
}

// The variational flow by the sixth-order Magnus integrator with three Gauss-Legendre nodes
// (Blanes, Casas and Ros, BIT 40 (2000) 434-450) on the trajectory's own steps, which CVODES chose
// to resolve the state's variation, and so the variation of A(t). Sixth order against the
// integrator's fifth at most: one Magnus step spans kPiecesPerStep steps of the integrator and
// stays well within its error. The propagator is an exponential, exact for constant A and stable
// however stiff A is.
constexpr int kPiecesPerStep = 2;

// Where the Magnus step that begins at `first` ends: kPiecesPerStep pieces, or more while they
// span at most kPiecesPerStep times the longest of them. After each event the integrator
// restarts with tiny steps that grow geometrically; those are merged into the step that follows
// them, which resolves A(t) over their span as well (a network of N joints restarts at every
// joint's events: most of its pieces are such).
int MagnusStepEnd(const DenseOutput& dense, int first, int end) {
  int last = std::min(first + kPiecesPerStep, end);
  double longest = 0;
  for (int p = first; p < last; ++p) longest = std::max(longest, dense.t_end(p) - dense.t_begin(p));
  while (last < end) {
    const double next = dense.t_end(last) - dense.t_begin(last);
    if (dense.t_end(last) - dense.t_begin(first) > kPiecesPerStep * std::max(longest, next)) break;
    longest = std::max(longest, next);
    ++last;
  }
  return last;
}

template <class M>
class MagnusFlow {
 public:
  MagnusFlow(const HybridModel& model, const Trajectory& trajectory, int dim)
      : trajectory_(trajectory), active_(model), n_(model.num_states()) {
    x_.resize(n_);
    jacobian_.resize(n_, n_);
    for (M* m : {&a1_, &a2_, &a3_, &alpha2_, &alpha3_, &c1_, &left_, &right_, &omega_, &product_,
                 &propagator_, &work_}) {
      m->setZero(dim, dim);
    }
  }

  // u <- U(t_end, t_begin) u over the dense output pieces [first, end) of a segment.
  void Step(const Segment& segment, int first, int end, M& u) {
    const DenseOutput& dense = trajectory_.dense;
    const double t = dense.t_begin(first);
    const double h = dense.t_end(end - 1) - t;
    if (h == 0) return;
    const double c = std::sqrt(15.0) / 10;
    Coefficient(segment, first, end, t + (0.5 - c) * h, a1_);
    Coefficient(segment, first, end, t + 0.5 * h, a2_);
    Coefficient(segment, first, end, t + (0.5 + c) * h, a3_);
    // alpha1 = h A2, alpha2 = sqrt(15) h / 3 (A3 - A1), alpha3 = 10 h / 3 (A3 - 2 A2 + A1);
    // C1 = [alpha1, alpha2], C2 = -[alpha1, 2 alpha3 + C1] / 60,
    // Omega = alpha1 + alpha3 / 12 + [-20 alpha1 - alpha3 + C1, alpha2 + C2] / 240.
    a2_ *= h;  // alpha1
    alpha2_ = (std::sqrt(15.0) * h / 3) * (a3_ - a1_);
    alpha3_ = (10 * h / 3) * (a3_ + a1_) - (20.0 / 3) * a2_;
    Commutator(a2_, alpha2_, c1_);
    right_ = 2 * alpha3_ + c1_;
    Commutator(a2_, right_, work_);
    right_ = alpha2_ - work_ / 60;
    left_ = c1_ - 20 * a2_ - alpha3_;
    Commutator(left_, right_, work_);
    omega_ = a2_ + alpha3_ / 12 + work_ / 240;
    // Eigen's scaling and squaring with Pade approximants (Higham 2005).
    propagator_ = omega_.exp();
    Multiply(propagator_, u, product_);
    u = product_;
  }

 private:
  void Coefficient(const Segment& segment, int first, int end, double t, M& a) {
    const DenseOutput& dense = trajectory_.dense;
    dense.Evaluate(dense.FindPiece(t, first, end), t, x_.data());
    active_.Jacobian(segment.discrete, x_.data(), jacobian_.data());
    a.topLeftCorner(n_, n_) = jacobian_;
  }
  static void Commutator(const M& x, const M& y, M& out) {
    out.noalias() = x.lazyProduct(y);
    out.noalias() -= y.lazyProduct(x);
  }

  const Trajectory& trajectory_;
  ActiveField active_;
  const int n_;
  Vector x_;
  Matrix jacobian_;
  M a1_, a2_, a3_, alpha2_, alpha3_, c1_, left_, right_, omega_, product_, propagator_, work_;
};

template <class M>
MonodromyResult MagnusMonodromy(const HybridModel& model, const Trajectory& trajectory, int dim) {
  const int n = model.num_states();
  MagnusFlow<M> flow(model, trajectory, dim);
  M u = M::Identity(dim, dim);
  MonodromyResult result;
  for (size_t s = 0; s < trajectory.segments.size(); ++s) {
    const Segment& segment = trajectory.segments[s];
    for (int piece = segment.first_piece; piece < segment.end_piece;) {
      const int end = MagnusStepEnd(trajectory.dense, piece, segment.end_piece);
      flow.Step(segment, piece, end, u);
      piece = end;
    }
    const auto [first, end] = trajectory.EventsEnding(s);
    for (size_t e = first; e < end; ++e) {
      u.topLeftCorner(n, n) = SaltationMatrix(trajectory.events[e]) * u.topLeftCorner(n, n);
    }
    // Once NaN or infinite, it stays so: stop at the segment where it happened.
    if (!u.allFinite()) {
      result.status = LinearFlowStatus::kNonFinite;
      result.message = "monodromy (Magnus sweep) stopped in " +
                       DescribeSegment(trajectory, static_cast<int>(s)) +
                       ": the variational flow is not finite (it left double range)";
      return result;
    }
  }
  result.matrix = u.topLeftCorner(n, n);
  return result;
}

}  // namespace

MonodromyResult Monodromy(const HybridModel& model, const Trajectory& trajectory) {
  const int n = model.num_states();
  if (n <= kPadded) return MagnusMonodromy<PaddedMatrix>(model, trajectory, kPadded);
  if (n <= kPadded2) return MagnusMonodromy<PaddedMatrix2>(model, trajectory, kPadded2);
  return MagnusMonodromy<Matrix>(model, trajectory, n);
}

MonodromyResult MonodromyByLinearFlow(const HybridModel& model, const Trajectory& trajectory,
                                      const Accuracy& accuracy) {
  const int n = model.num_states();
  ActiveField active(model);
  LinearFlow flow(
      n, n, accuracy,
      [&active](const DiscreteState& d, const double* x, double* a) { active.Jacobian(d, x, a); },
      VariationalTolerances(model.spec(), accuracy, n, n));
  Matrix u = Matrix::Identity(n, n);
  const auto& segments = trajectory.segments;
  MonodromyResult result;
  for (size_t s = 0; s < segments.size(); ++s) {
    result.status =
        flow.Integrate(trajectory, static_cast<int>(s), segments[s].t_begin, segments[s].t_end, u);
    if (!result.ok()) {
      result.message = "monodromy (linear-flow sweep) stopped in " +
                       DescribeSegment(trajectory, static_cast<int>(s)) + " " + flow.message();
      return result;
    }
    const auto [first, end] = trajectory.EventsEnding(s);
    for (size_t e = first; e < end; ++e) u = SaltationMatrix(trajectory.events[e]) * u;
  }
  result.matrix = std::move(u);
  return result;
}

}  // namespace nsprc
