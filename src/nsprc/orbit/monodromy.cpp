#include "nsprc/orbit/monodromy.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>

#include "nsprc/model/active_field.h"
#include "nsprc/orbit/small_matrix_exp.h"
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
    Step(segment, first, end, dense.t_begin(first), dense.t_end(end - 1), u);
  }
  // The same over [t, t_end] inside those pieces.
  void Step(const Segment& segment, int first, int end, double t, double t_end, M& u) {
    const double h = t_end - t;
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
    // Scaling and squaring with Pade approximants (Higham 2005).
    if constexpr (M::RowsAtCompileTime == Eigen::Dynamic) {
      propagator_ = omega_.exp();
    } else {
      exp_.Compute(omega_, propagator_);
    }
    Multiply(propagator_, u, product_);
    u = product_;
  }
  // The last step's propagator (the identity's for a step of zero length is not set: see Step).
  const M& propagator() const { return propagator_; }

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
  SmallMatrixExp<M> exp_;  // used for the fixed sizes only
};

template <class M>
MonodromyResult MagnusMonodromy(const HybridModel& model, const Trajectory& trajectory, int dim,
                                StepPropagators* propagators) {
  const int n = model.num_states();
  MagnusFlow<M> flow(model, trajectory, dim);
  M u = M::Identity(dim, dim);
  MonodromyResult result;
  const M identity = M::Identity(dim, dim);
  if (propagators) {
    propagators->n = n;
    propagators->steps.clear();
    propagators->matrices.clear();
    // A step spans kPiecesPerStep pieces or more, but the last of a segment: no reallocation.
    const size_t steps = trajectory.dense.num_pieces() / kPiecesPerStep + trajectory.segments.size();
    propagators->steps.reserve(steps);
    propagators->matrices.reserve(steps * n * n);
    propagators->model_name = model.name();
    propagators->parameters = model.parameters();
    propagators->choices = model.choices();
  }
  for (size_t s = 0; s < trajectory.segments.size(); ++s) {
    const Segment& segment = trajectory.segments[s];
    for (int piece = segment.first_piece; piece < segment.end_piece;) {
      const int end = MagnusStepEnd(trajectory.dense, piece, segment.end_piece);
      flow.Step(segment, piece, end, u);
      if (propagators) {
        propagators->steps.push_back({static_cast<int>(s), piece, end});
        const bool empty = trajectory.dense.t_end(end - 1) == trajectory.dense.t_begin(piece);
        const M& step = empty ? identity : flow.propagator();
        for (int j = 0; j < n; ++j) {
          propagators->matrices.insert(propagators->matrices.end(), step.col(j).data(),
                                       step.col(j).data() + n);
        }
      }
      piece = end;
    }
    const auto [first, end] = trajectory.EventsEnding(s);
    if (end == trajectory.events.size() && end > first) result.before_return = u.topLeftCorner(n, n);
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

MonodromyResult Monodromy(const HybridModel& model, const Trajectory& trajectory,
                          StepPropagators* propagators) {
  const int n = model.num_states();
  if (n <= kPadded) return MagnusMonodromy<PaddedMatrix>(model, trajectory, kPadded, propagators);
  if (n <= kPadded2) {
    return MagnusMonodromy<PaddedMatrix2>(model, trajectory, kPadded2, propagators);
  }
  return MagnusMonodromy<Matrix>(model, trajectory, n, propagators);
}

bool StepPropagators::HoldFor(const HybridModel& m, const Accuracy& a) const {
  return model_name == m.name() && parameters.size() == m.parameters().size() &&
         parameters == m.parameters() && choices == m.choices() && accuracy.rtol == a.rtol &&
         accuracy.atol.all == a.atol.all && accuracy.atol.by_name == a.atol.by_name;
}

// One flow of each size behind the interface.
struct MagnusPropagator::Impl {
  virtual ~Impl() = default;
  virtual void Compute(int segment, int first, int end, double t0, double t1, Matrix& u) = 0;
};

namespace {

template <class M>
struct MagnusPropagatorOf final : MagnusPropagator::Impl {
  MagnusPropagatorOf(const HybridModel& model, const Trajectory& trajectory, int dim)
      : trajectory_(trajectory), flow_(model, trajectory, dim), n_(model.num_states()), dim_(dim) {}
  void Compute(int segment, int first, int end, double t0, double t1, Matrix& u) override {
    u_ = M::Identity(dim_, dim_);
    flow_.Step(trajectory_.segments[segment], first, end, t0, t1, u_);
    u = u_.topLeftCorner(n_, n_);
  }
  const Trajectory& trajectory_;
  MagnusFlow<M> flow_;
  const int n_, dim_;
  M u_;
};

}  // namespace

MagnusPropagator::MagnusPropagator(const HybridModel& model, const Trajectory& trajectory) {
  const int n = model.num_states();
  if (n <= kPadded) {
    impl_ = std::make_unique<MagnusPropagatorOf<PaddedMatrix>>(model, trajectory, kPadded);
  } else if (n <= kPadded2) {
    impl_ = std::make_unique<MagnusPropagatorOf<PaddedMatrix2>>(model, trajectory, kPadded2);
  } else {
    impl_ = std::make_unique<MagnusPropagatorOf<Matrix>>(model, trajectory, n);
  }
}

MagnusPropagator::~MagnusPropagator() = default;

void MagnusPropagator::Compute(int segment, int first_piece, int end_piece, double t0, double t1,
                               Matrix& u) {
  impl_->Compute(segment, first_piece, end_piece, t0, t1, u);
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
