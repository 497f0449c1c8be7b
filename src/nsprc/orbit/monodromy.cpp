#include "nsprc/orbit/monodromy.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <exception>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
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
// Two sizes: one joint (sns-hip has 7 states) and two; a network's groups of coupled states
// (StateGroups) take the smallest that holds them.
constexpr int kPadded = 8;
using PaddedMatrix = Eigen::Matrix<double, kPadded, kPadded>;
constexpr int kPadded2 = 16;
using PaddedMatrix2 = Eigen::Matrix<double, kPadded2, kPadded2>;
// A network's groups are often smaller still (a joint's 7 states fall into groups of 3, 2 and 2
// between events): 4 x 4 products cost an eighth of 8 x 8 ones.
constexpr int kPaddedSmall = 4;
using PaddedMatrixSmall = Eigen::Matrix<double, kPaddedSmall, kPaddedSmall>;

// a b: for fixed sizes coefficient-based, no blocking or packing overhead at this size; for
// dynamic sizes (networks) Eigen's blocked, vectorised product.
template <class M>
auto Times(const M& a, const M& b) {
  if constexpr (M::RowsAtCompileTime == Eigen::Dynamic) {
    return a * b;
  } else {
    return a.lazyProduct(b);
  }
}

template <class M>
void Commutator(const M& x, const M& y, M& out) {
  out.noalias() = Times(x, y);
  out.noalias() -= Times(y, x);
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
int MagnusStepEnd(const DenseOutput& dense, int first, int end,
                  int pieces_per_step = kPiecesPerStep) {
  int last = std::min(first + pieces_per_step, end);
  double longest = 0;
  for (int p = first; p < last; ++p) longest = std::max(longest, dense.t_end(p) - dense.t_begin(p));
  while (last < end) {
    const double next = dense.t_end(last) - dense.t_begin(last);
    if (dense.t_end(last) - dense.t_begin(first) > pieces_per_step * std::max(longest, next)) {
      break;
    }
    longest = std::max(longest, next);
    ++last;
  }
  return last;
}

// The Gauss-Legendre nodes of a step [t, t + h], as fractions of h.
constexpr double kNodeOffset = 0.3872983346207417;  // sqrt(15) / 10
constexpr double kNodes[3] = {0.5 - kNodeOffset, 0.5, 0.5 + kNodeOffset};

// exp(Omega) of one Magnus step of length h from A at its three nodes (overwritten).
template <class M>
class MagnusExponential {
 public:
  explicit MagnusExponential(int dim) {
    for (M* m : {&alpha2_, &alpha3_, &c1_, &left_, &right_, &omega_, &work_}) m->setZero(dim, dim);
  }

  void Compute(double h, M& a1, M& a2, M& a3, M& propagator) {
    // alpha1 = h A2, alpha2 = sqrt(15) h / 3 (A3 - A1), alpha3 = 10 h / 3 (A3 - 2 A2 + A1);
    // C1 = [alpha1, alpha2], C2 = -[alpha1, 2 alpha3 + C1] / 60,
    // Omega = alpha1 + alpha3 / 12 + [-20 alpha1 - alpha3 + C1, alpha2 + C2] / 240.
    a2 *= h;  // alpha1
    alpha2_ = (std::sqrt(15.0) * h / 3) * (a3 - a1);
    alpha3_ = (10 * h / 3) * (a3 + a1) - (20.0 / 3) * a2;
    Commutator(a2, alpha2_, c1_);
    right_ = 2 * alpha3_ + c1_;
    Commutator(a2, right_, work_);
    right_ = alpha2_ - work_ / 60;
    left_ = c1_ - 20 * a2 - alpha3_;
    Commutator(left_, right_, work_);
    omega_ = a2 + alpha3_ / 12 + work_ / 240;
    // Scaling and squaring with Pade approximants (Higham 2005).
    if constexpr (M::RowsAtCompileTime == Eigen::Dynamic) {
      propagator = omega_.exp();
    } else {
      exp_.Compute(omega_, propagator);
    }
  }

 private:
  M alpha2_, alpha3_, c1_, left_, right_, omega_, work_;
  SmallMatrixExp<M> exp_;  // used for the fixed sizes only
};

// One Magnus step's matrices in the size M: A at the three nodes, and the step's propagator.
template <class M>
struct MagnusWork {
  explicit MagnusWork(int dim) : exp(dim) {
    for (M* m : {&a[0], &a[1], &a[2], &propagator}) m->setZero(dim, dim);
  }
  // propagator = exp(Omega) over a step of length h (a[] is overwritten).
  void Compute(double h) { exp.Compute(h, a[0], a[1], a[2], propagator); }

  M a[3], propagator;
  MagnusExponential<M> exp;
};

// The Jacobians of the active field at a step's three nodes.
class StepJacobians {
 public:
  StepJacobians(const HybridModel& model, const Trajectory& trajectory)
      : trajectory_(trajectory), active_(model), x_(model.num_states()) {}

  void At(const Segment& segment, int first, int end, double t, double* a) {
    const DenseOutput& dense = trajectory_.dense;
    dense.Evaluate(dense.FindPiece(t, first, end), t, x_.data());
    active_.Jacobian(segment.discrete, x_.data(), a);
  }
  // Where the segment's Jacobians can be nonzero (ActiveField::JacobianStructure), after At.
  const std::vector<std::vector<int>>* Structure(const Segment& segment) {
    return active_.JacobianStructure(segment.discrete, x_.data());
  }

 private:
  const Trajectory& trajectory_;
  ActiveField active_;
  Vector x_;
};

// A kept step without groups: the identity (a step of zero length).
const std::vector<std::vector<int>> kIdentity;

// The flow of the whole state in one fixed-size matrix M (zero-padded to `dim`).
template <class M>
class MagnusFlow {
 public:
  MagnusFlow(const HybridModel& model, const Trajectory& trajectory, int dim)
      : jacobians_(model, trajectory), n_(model.num_states()), work_(dim) {
    jacobian_.resize(n_, n_);
    product_.setZero(dim, dim);
  }

  // u <- U(t_end, t_begin) u over [t, t_end] inside the dense-output pieces [first, end) of a
  // segment.
  void Step(const Segment& segment, int first, int end, double t, double t_end, M& u) {
    const double h = t_end - t;
    if (h == 0) return;
    for (int k = 0; k < 3; ++k) {
      jacobians_.At(segment, first, end, t + kNodes[k] * h, jacobian_.data());
      work_.a[k].topLeftCorner(n_, n_) = jacobian_;
    }
    work_.Compute(h);
    product_.noalias() = Times(work_.propagator, u);
    u = product_;
  }
  void Flush(M&) {}  // every step is applied at once
  // Appends the last step's propagator (one group, every state) to `out`.
  void Keep(bool empty, StepPropagators::Step step, StepPropagators& out) {
    if (all_.empty()) {
      all_.emplace_back(n_);
      for (int i = 0; i < n_; ++i) all_[0][i] = i;
    }
    kept_ = work_.propagator.topLeftCorner(n_, n_);
    out.Append(step, empty ? kIdentity : all_, kept_.data());
  }

 private:
  StepJacobians jacobians_;
  const int n_;
  Matrix jacobian_;
  MagnusWork<M> work_;
  M product_;
  Matrix kept_;
  std::vector<std::vector<int>> all_;
};

// The states a step's Jacobians do not couple, in groups: with no entry between two groups in
// any of the three, Omega and its exponential are block diagonal, and each block is computed on
// its own. A network's joints are such groups wherever its pathways act only through jumps at
// switching surfaces (sns-chain: three small exponentials per joint, of 3, 2 and 2 states,
// instead of one of 7 N).
class StateGroups {
 public:
  explicit StateGroups(int n) : parent_(n), group_of_(n) {}

  // `structure`: where the Jacobians can be nonzero (null: anywhere).
  void Find(const Matrix (&a)[3], const std::vector<std::vector<int>>* structure) {
    const int n = static_cast<int>(parent_.size());
    for (int i = 0; i < n; ++i) parent_[i] = i;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        if (i != j && (a[0](i, j) != 0 || a[1](i, j) != 0 || a[2](i, j) != 0)) Join(i, j);
      }
    }
    // Groups numbered by their first state, members ascending: the same order every time. The
    // member lists keep their memory from step to step.
    size_t groups = 0;
    for (int i = 0; i < n; ++i) {
      const int root = Root(i);
      if (root == i) {
        if (groups == members_.size()) members_.emplace_back();
        members_[groups].clear();
        group_of_[i] = static_cast<int>(groups++);
      } else {
        group_of_[i] = group_of_[root];
      }
      members_[group_of_[i]].push_back(i);
    }
    members_.resize(groups);
    couplers_.clear();
    auto add_coupler = [&](int i, int j) {
      if (group_of_[i] != group_of_[j]) couplers_.push_back(i + static_cast<Eigen::Index>(n) * j);
    };
    for (int j = 0; j < n; ++j) {
      if (structure != nullptr) {
        for (int i : (*structure)[j]) add_coupler(i, j);
      } else {
        for (int i = 0; i < n; ++i) add_coupler(i, j);
      }
    }
  }

  // Whether the groups last found still split the three Jacobians: no entry couples two of them
  // (a non-finite one counts as coupling). Only the entries between groups that the Jacobians'
  // structure allows are read (some hundreds of a network's n^2), where Find joins entry by
  // entry: the common case between events.
  bool StillHold(const Matrix (&a)[3]) const {
    if (members_.empty()) return false;
    for (const Matrix& m : a) {
      const double* entries = m.data();
      for (Eigen::Index at : couplers_) {
        if (entries[at] != 0) return false;
      }
    }
    return true;
  }
  const std::vector<std::vector<int>>& members() const { return members_; }

 private:
  int Root(int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void Join(int i, int j) {
    const int a = Root(i), b = Root(j);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);  // the root is a group's first state
  }

  std::vector<int> parent_, group_of_;
  std::vector<std::vector<int>> members_;
  // The entries between two groups the structure allows (all without one), column-major.
  std::vector<Eigen::Index> couplers_;
};

// The flow of a larger state (a network) in a dynamic matrix, one exponential per group of
// states the step couples (StateGroups), in the fixed size that holds it when it is small.
class BlockMagnusFlow {
 public:
  // With `keep`, each step's propagator is kept for Keep.
  BlockMagnusFlow(const HybridModel& model, const Trajectory& trajectory, bool keep)
      : jacobians_(model, trajectory),
        n_(model.num_states()),
        keep_(keep),
        groups_(n_),
        tiny_(kPaddedSmall),
        small_(kPadded),
        medium_(kPadded2),
        large_(n_) {
    for (Matrix& a : a_) a.resize(n_, n_);
  }

  // As MagnusFlow::Step.
  void Step(const Segment& segment, int first, int end, double t, double t_end, Matrix& u) {
    const double h = t_end - t;
    if (h == 0) return;
    for (int k = 0; k < 3; ++k) jacobians_.At(segment, first, end, t + kNodes[k] * h, a_[k].data());
    // Found afresh at each segment's first step (its discrete state may couple other states),
    // then kept while they hold.
    if (&segment != segment_ || !groups_.StillHold(a_)) {
      groups_.Find(a_, jacobians_.Structure(segment));
      segment_ = &segment;
      if (groups_.members() != pending_groups_) {
        Flush(u);
        pending_groups_ = groups_.members();
        pending_.assign(pending_groups_.size(), PaddedMatrix::Identity());
      }
    }
    kept_.clear();
    for (size_t g = 0; g < pending_groups_.size(); ++g) {
      const std::vector<int>& members = pending_groups_[g];
      const int m = static_cast<int>(members.size());
      if (m <= kPaddedSmall) {  // in the top left corner of its pending product
        Exponential(members, h, tiny_);
        auto pending = pending_[g].topLeftCorner<kPaddedSmall, kPaddedSmall>();
        tiny_product_.noalias() = tiny_.propagator.lazyProduct(pending);
        pending = tiny_product_;
        pending_changed_ = true;
      } else if (m <= kPadded) {
        Exponential(members, h, small_);
        product_.noalias() = small_.propagator.lazyProduct(pending_[g]);
        pending_[g] = product_;
        pending_changed_ = true;
      } else if (m <= kPadded2) {
        Apply(members, Exponential(members, h, medium_), u);
      } else {
        Apply(members, Exponential(members, h, large_), u);
      }
    }
  }
  // Applies the small groups' propagators since the last call to u: the sweep calls it at the
  // end of every segment (before its jumps), and Step when the groups change.
  void Flush(Matrix& u) {
    if (!pending_changed_) return;
    for (size_t g = 0; g < pending_groups_.size(); ++g) {
      const std::vector<int>& members = pending_groups_[g];
      const int m = static_cast<int>(members.size());
      if (m > kPadded) continue;
      Apply(members, pending_[g].topLeftCorner(m, m), u);
      pending_[g].setIdentity();
    }
    pending_changed_ = false;
  }
  // The next step finds its groups afresh.
  void Regroup() { segment_ = nullptr; }
  // Appends the last step's propagator, block by block, to `out`.
  void Keep(bool empty, StepPropagators::Step step, StepPropagators& out) const {
    out.Append(step, empty ? kIdentity : pending_groups_, kept_.data());
  }

 private:
  // The group's propagator over the step, in the top left corner of work.propagator.
  template <class M>
  Eigen::Block<M> Exponential(const std::vector<int>& members, double h, MagnusWork<M>& work) {
    const int m = static_cast<int>(members.size());
    // The padding of a group smaller than the last one must be zero again.
    const int dim = M::RowsAtCompileTime == Eigen::Dynamic ? m : M::RowsAtCompileTime;
    for (int k = 0; k < 3; ++k) {
      work.a[k].setZero(dim, dim);
      for (int c = 0; c < m; ++c) {
        for (int r = 0; r < m; ++r) work.a[k](r, c) = a_[k](members[r], members[c]);
      }
    }
    work.Compute(h);
    if (keep_) {
      const size_t at = kept_.size();
      kept_.resize(at + m * m);
      Eigen::Map<Matrix>(kept_.data() + at, m, m) = work.propagator.topLeftCorner(m, m);
    }
    return work.propagator.topLeftCorner(m, m);
  }
  // u's rows of the group <- e times them.
  template <class E>
  void Apply(const std::vector<int>& members, const E& e, Matrix& u) {
    rows_.noalias() = e * u(members, Eigen::all);
    u(members, Eigen::all) = rows_;
  }

  StepJacobians jacobians_;
  const int n_;
  const bool keep_;
  Matrix a_[3];
  StateGroups groups_;
  const Segment* segment_ = nullptr;  // the segment the groups were found in
  MagnusWork<PaddedMatrixSmall> tiny_;
  MagnusWork<PaddedMatrix> small_;
  MagnusWork<PaddedMatrix2> medium_;
  MagnusWork<Matrix> large_;
  Matrix rows_;
  std::vector<double> kept_;  // the last step's blocks, with `keep`
  // The groups of the steps since the groups last changed, and the product of their small
  // groups' propagators: one 8 x 8 product per group and step instead of one of 8 x n.
  std::vector<std::vector<int>> pending_groups_;
  std::vector<PaddedMatrix> pending_;
  PaddedMatrix product_;
  PaddedMatrixSmall tiny_product_;
  bool pending_changed_ = false;
};

// u <- S u for a jump's saltation matrix S. Most of a network's jumps change a few states (S - I
// has few nonzero rows): only those rows are updated.
void ApplyJump(const Matrix& s, Matrix& u) {
  const int n = static_cast<int>(s.rows());
  std::vector<int> changed;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (s(i, j) != (i == j ? 1.0 : 0.0)) {
        changed.push_back(i);
        break;
      }
    }
  }
  if (2 * changed.size() > static_cast<size_t>(n)) {
    u = s * u;
    return;
  }
  const Matrix rows = s(changed, Eigen::all) * u;
  u(changed, Eigen::all) = rows;
}

template <class M>
void ApplyJump(const Matrix& s, M& u, int n) {
  if constexpr (M::RowsAtCompileTime == Eigen::Dynamic) {
    ApplyJump(s, u);
  } else {
    u.topLeftCorner(n, n) = s * u.topLeftCorner(n, n);
  }
}

// The sweep over segments [begin, end) of the trajectory and the events that end them, from
// U = I: one part of the monodromy.
template <class M>
struct SweepPart {
  M u;
  Matrix before_return;  // at the part's last events (the return's, in the last part)
  StepPropagators kept;  // with `keep`, until they outgrow their share of the budget
  bool kept_all = true;
  int non_finite = -1;  // the segment where u stopped being finite
};

template <class Flow, class M>
void Sweep(const Trajectory& trajectory, Flow& flow, int n, size_t begin, size_t end, bool keep,
           int pieces_per_step, size_t budget, SweepPart<M>& part) {
  const DenseOutput& dense = trajectory.dense;
  M& u = part.u;
  for (size_t s = begin; s < end; ++s) {
    const Segment& segment = trajectory.segments[s];
    for (int piece = segment.first_piece; piece < segment.end_piece;) {
      const int last = MagnusStepEnd(dense, piece, segment.end_piece, pieces_per_step);
      const double t0 = dense.t_begin(piece), t1 = dense.t_end(last - 1);
      flow.Step(segment, piece, last, t0, t1, u);
      if (keep && part.kept_all) {
        flow.Keep(t1 == t0, {static_cast<int>(s), piece, last}, part.kept);
        if (part.kept.doubles > budget) {
          part.kept = StepPropagators();
          part.kept_all = false;
        }
      }
      piece = last;
    }
    flow.Flush(u);
    const auto [first, after] = trajectory.EventsEnding(s);
    if (after == trajectory.events.size() && after > first) {
      part.before_return = u.topLeftCorner(n, n);
    }
    for (size_t e = first; e < after; ++e) ApplyJump(SaltationMatrix(trajectory.events[e]), u, n);
    // Once NaN or infinite, it stays so: stop at the segment where it happened.
    if (!u.allFinite()) {
      part.non_finite = static_cast<int>(s);
      return;
    }
  }
}

// Below this many dense-output pieces the sweep is not split: a thread would cost more than it
// saves.
constexpr int kPiecesToSplit = 400;

// The monodromy in two parts, the period's first and second half (by pieces, at a segment
// boundary), swept at once on two threads when there are two, and multiplied: M = U2 U1. The
// split does not depend on the threads, so neither do the numbers.
template <class MakeFlow, class M>
MonodromyResult MagnusSweep(const HybridModel& model, const Trajectory& trajectory,
                            const MakeFlow& make_flow, const M& identity,
                            StepPropagators* propagators, int pieces_per_step) {
  const int n = model.num_states();
  const size_t segments = trajectory.segments.size();
  size_t split = 0;  // the second part's first segment (0: one part)
  if (trajectory.dense.num_pieces() >= kPiecesToSplit) {
    // The segment boundary nearest the middle piece.
    const int half = trajectory.dense.num_pieces() / 2;
    int best = half;
    for (size_t s = 1; s < segments; ++s) {
      const int distance = std::abs(trajectory.segments[s].first_piece - half);
      if (distance < best) {
        best = distance;
        split = s;
      }
    }
  }
  const bool keep = propagators != nullptr;
  SweepPart<M> first{identity}, second{identity};
  std::exception_ptr failure;
  auto sweep_second = [&] {
    try {
      auto flow = make_flow();
      Sweep(trajectory, flow, n, split, segments, keep, pieces_per_step,
            kMaxStoredPropagatorDoubles / 2, second);
    } catch (...) {
      failure = std::current_exception();
    }
  };
  std::thread other;
  if (split > 0 && std::thread::hardware_concurrency() > 1) {
    try {
      other = std::thread(sweep_second);
    } catch (const std::system_error&) {  // no thread to be had: the second half runs here
    }
  }
  try {
    auto flow = make_flow();
    Sweep(trajectory, flow, n, 0, split > 0 ? split : segments, keep, pieces_per_step,
          split > 0 ? kMaxStoredPropagatorDoubles / 2 : kMaxStoredPropagatorDoubles, first);
  } catch (...) {
    if (other.joinable()) other.join();
    throw;
  }
  if (other.joinable()) {
    other.join();
  } else if (split > 0) {
    sweep_second();
  }
  if (failure) std::rethrow_exception(failure);

  MonodromyResult result;
  const int non_finite = first.non_finite >= 0 ? first.non_finite : second.non_finite;
  if (non_finite >= 0) {
    result.status = LinearFlowStatus::kNonFinite;
    result.message = "monodromy (Magnus sweep) stopped in " +
                     DescribeSegment(trajectory, non_finite) +
                     ": the variational flow is not finite (it left double range)";
    return result;
  }
  if (split > 0) {
    if (second.before_return.size() > 0) {
      second.before_return = second.before_return * first.u.topLeftCorner(n, n);
    }
    const Matrix product = second.u.topLeftCorner(n, n) * first.u.topLeftCorner(n, n);
    first.u.topLeftCorner(n, n) = product;
    if (!product.allFinite()) {
      result.status = LinearFlowStatus::kNonFinite;
      result.message = "monodromy (Magnus sweep): the product of the period's two halves is not "
                       "finite (the variational flow left double range)";
      return result;
    }
  }
  result.matrix = first.u.topLeftCorner(n, n);
  result.before_return = split > 0 && second.before_return.size() > 0
                             ? std::move(second.before_return)
                             : std::move(first.before_return);
  result.propagators_kept = keep && first.kept_all && second.kept_all;
  if (result.propagators_kept) {
    *propagators = std::move(first.kept);
    propagators->Append(std::move(second.kept));
    propagators->n = n;
    propagators->model_name = model.name();
    propagators->parameters = model.parameters();
    propagators->choices = model.choices();
  }
  return result;
}

}  // namespace

MonodromyResult Monodromy(const HybridModel& model, const Trajectory& trajectory,
                          StepPropagators* propagators, bool coarse) {
  const int n = model.num_states();
  const int pieces_per_step = coarse ? 3 * kPiecesPerStep : kPiecesPerStep;
  // Each part of the sweep makes its own flow (its own workspace): the flows are built in place.
  if (n <= kPadded) {
    return MagnusSweep(
        model, trajectory,
        [&] { return MagnusFlow<PaddedMatrix>(model, trajectory, kPadded); },
        PaddedMatrix::Identity().eval(), propagators, pieces_per_step);
  }
  MonodromyStream chunks(model, coarse, propagators != nullptr);
  return chunks.Finish(trajectory, propagators);
}

bool SweepsInChunks(const HybridModel& model) { return model.num_states() > kPadded; }

namespace {

// A chunk's first segment is one whose first piece lies at least this many pieces after the
// last chunk's: a network's period (sns-chain-10: 13,700 pieces) makes a dozen, enough for the
// two threads to share them evenly, and few enough that multiplying their flows costs nothing.
constexpr int kChunkPieces = 1024;

// The segment where the chunk that begins at segment `begin` ends: the first one (before the
// last, which a recording may still be writing) at least kChunkPieces pieces on; 0 if none is.
size_t ChunkEnd(const Trajectory& trajectory, size_t begin) {
  const auto& segments = trajectory.segments;
  for (size_t s = begin + 1; s + 1 < segments.size(); ++s) {
    if (segments[s].first_piece - segments[begin].first_piece >= kChunkPieces) return s;
  }
  return 0;
}

}  // namespace

struct MonodromyStream::Impl {
  struct Chunk {
    Trajectory slice;  // its segments, events and pieces, numbered from 0
    int first_segment = 0, first_piece = 0;  // where they are in the whole record
    SweepPart<Matrix> part;
    bool done = false;
  };

  Impl(const HybridModel& model, bool coarse, bool keep)
      : model(model), coarse(coarse), keep(keep) {}

  // Hands over every complete chunk of `recording` not handed over yet (under the lock); true if
  // any.
  bool HandOverChunks(const Trajectory& recording) {
    bool handed = false;
    for (size_t end = ChunkEnd(recording, next_segment); end > 0;
         end = ChunkEnd(recording, next_segment)) {
      HandOver(recording, end);
      handed = true;
    }
    return handed;
  }

  // Hands over segments [next_segment, end) as a chunk (under the lock).
  void HandOver(const Trajectory& recording, size_t end) {
    Chunk& chunk = chunks.emplace_back();
    chunk.slice = recording.Slice(next_segment, end);
    chunk.first_segment = static_cast<int>(next_segment);
    chunk.first_piece = recording.segments[next_segment].first_piece;
    chunk.part.u = Matrix::Identity(model.num_states(), model.num_states());
    next_segment = end;
  }

  // Sweeps chunks until none is waiting and the recording is complete (or the stream stops).
  void Work() {
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      changed.wait(lock, [&] { return stop || taken < chunks.size() || complete; });
      if (stop || taken == chunks.size()) return;
      Chunk& chunk = chunks[taken++];
      const bool keep_this = keep && kept_all;
      const size_t budget = kMaxStoredPropagatorDoubles - std::min(kept_doubles, kMaxStoredPropagatorDoubles);
      lock.unlock();
      try {
        BlockMagnusFlow flow(model, chunk.slice, keep_this);
        Sweep(chunk.slice, flow, model.num_states(), 0, chunk.slice.segments.size(), keep_this,
              coarse ? 3 * kPiecesPerStep : kPiecesPerStep, budget, chunk.part);
      } catch (...) {
        lock.lock();
        if (!failure) failure = std::current_exception();
        stop = true;
        changed.notify_all();
        return;
      }
      lock.lock();
      chunk.done = true;
      kept_doubles += chunk.part.kept.doubles;
      if (kept_all && (!keep_this || !chunk.part.kept_all || kept_doubles > kMaxStoredPropagatorDoubles)) {
        kept_all = false;
        for (Chunk& c : chunks) {  // what the others kept goes too (those being swept: when done)
          if (c.done) c.part.kept = StepPropagators();
        }
      } else if (!kept_all) {
        chunk.part.kept = StepPropagators();
      }
      changed.notify_all();
    }
  }

  void StartWorker() {
    if (worker.joinable() || std::thread::hardware_concurrency() < 2) return;
    try {
      worker = std::thread([this] { Work(); });
    } catch (const std::system_error&) {  // no thread to be had: Finish sweeps them all
    }
  }

  void StopWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex);
      stop = true;
    }
    changed.notify_all();
    if (worker.joinable()) worker.join();
  }

  MonodromyResult Assemble(const Trajectory& whole, StepPropagators* propagators);

  const HybridModel& model;
  const bool coarse, keep;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<Chunk> chunks;  // handed over, in order (a deque: its elements never move)
  size_t taken = 0;          // chunks a thread took
  size_t next_segment = 0;   // the first segment not handed over
  bool complete = false;     // the last chunk handed over
  bool stop = false;
  std::exception_ptr failure;
  size_t kept_doubles = 0;
  bool kept_all = true;
  std::thread worker;
};

MonodromyResult MonodromyStream::Impl::Assemble(const Trajectory& whole,
                                                StepPropagators* propagators) {
  const int n = model.num_states();
  MonodromyResult result;
  for (const Chunk& chunk : chunks) {
    if (chunk.part.non_finite < 0) continue;
    result.status = LinearFlowStatus::kNonFinite;
    result.message = "monodromy (Magnus sweep) stopped in " +
                     DescribeSegment(whole, chunk.first_segment + chunk.part.non_finite) +
                     ": the variational flow is not finite (it left double range)";
    return result;
  }
  // M = U_J ... U_1; the flow before the return's jumps is the last chunk's before them.
  Matrix u = std::move(chunks.front().part.u);
  for (size_t c = 1; c < chunks.size(); ++c) {
    if (c + 1 == chunks.size() && chunks[c].part.before_return.size() > 0) {
      result.before_return = chunks[c].part.before_return * u;
    }
    u = (chunks[c].part.u * u).eval();
  }
  if (chunks.size() == 1) result.before_return = std::move(chunks.front().part.before_return);
  if (!u.allFinite()) {
    result.status = LinearFlowStatus::kNonFinite;
    result.message = "monodromy (Magnus sweep): the product of the period's chunks is not finite "
                     "(the variational flow left double range)";
    return result;
  }
  result.matrix = std::move(u);
  result.propagators_kept = keep && kept_all && propagators != nullptr;
  if (result.propagators_kept) {
    *propagators = StepPropagators();
    for (Chunk& chunk : chunks) {
      propagators->Append(std::move(chunk.part.kept), chunk.first_segment, chunk.first_piece);
    }
    propagators->n = n;
    propagators->model_name = model.name();
    propagators->parameters = model.parameters();
    propagators->choices = model.choices();
  }
  return result;
}

MonodromyStream::MonodromyStream(const HybridModel& model, bool coarse, bool keep_propagators)
    : impl_(std::make_unique<Impl>(model, coarse, keep_propagators)) {}

MonodromyStream::~MonodromyStream() { Stop(); }

bool MonodromyStream::coarse() const { return impl_->coarse; }

void MonodromyStream::Recorded(const Trajectory& so_far) {
  Impl& m = *impl_;
  bool handed = false;
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    if (m.stop || m.complete) return;
    handed = m.HandOverChunks(so_far);
  }
  if (handed) {
    m.StartWorker();
    m.changed.notify_all();
  }
}

MonodromyResult MonodromyStream::Finish(const Trajectory& whole, StepPropagators* propagators) {
  Impl& m = *impl_;
  if (whole.segments.empty()) throw std::logic_error("MonodromyStream::Finish: no segments");
  bool failed = false;  // a chunk's sweep threw while the recording went on
  {
    std::lock_guard<std::mutex> lock(m.mutex);
    failed = m.failure != nullptr;
    if (m.stop && !failed) throw std::logic_error("MonodromyStream::Finish: stopped");
    if (!failed) {
      m.HandOverChunks(whole);
      m.HandOver(whole, whole.segments.size());
      m.complete = true;
    }
  }
  if (!failed) {
    if (m.chunks.size() > 1) m.StartWorker();
    m.changed.notify_all();
    m.Work();  // this thread sweeps too, until every chunk is taken
  }
  m.StopWorker();  // the worker ends with the chunk it took
  if (m.failure) std::rethrow_exception(m.failure);
  return m.Assemble(whole, propagators);
}

void MonodromyStream::Stop() { impl_->StopWorker(); }

bool StepPropagators::HoldFor(const HybridModel& m, const Accuracy& a) const {
  return model_name == m.name() && parameters.size() == m.parameters().size() &&
         parameters == m.parameters() && choices == m.choices() && accuracy.rtol == a.rtol &&
         accuracy.atol.all == a.atol.all && accuracy.atol.by_name == a.atol.by_name;
}

void StepPropagators::Append(const Step& step, const std::vector<std::vector<int>>& groups,
                             const double* blocks) {
  Step added = step;
  if (groups.empty()) {
    added.groups = -1;
  } else {
    // Groups change at the jumps that couple them: most steps share the last step's set.
    if (group_sets.empty() || group_sets.back() != groups) group_sets.push_back(groups);
    added.groups = static_cast<int>(group_sets.size()) - 1;
    size_t size = 0;
    for (const std::vector<int>& g : groups) size += g.size() * g.size();
    added.blocks = matrices.Append(blocks, size);
    doubles += size;
  }
  steps.push_back(added);
}

void StepPropagators::Append(StepPropagators&& later, int first_segment, int first_piece) {
  if (&later == this) throw std::logic_error("StepPropagators::Append: appended to itself");
  const int sets = static_cast<int>(group_sets.size());
  const std::uint32_t chunks = matrices.Splice(std::move(later.matrices));
  doubles += later.doubles;
  group_sets.insert(group_sets.end(), later.group_sets.begin(), later.group_sets.end());
  for (Step step : later.steps) {
    step.segment += first_segment;
    step.first_piece += first_piece;
    step.end_piece += first_piece;
    if (step.groups >= 0) {
      step.groups += sets;
      step.blocks.chunk += chunks;
    }
    steps.push_back(step);
  }
  later = StepPropagators();  // its blocks are ours now
}

void StepPropagators::ApplyTransposed(size_t step, const Vector& z, Vector& out) const {
  const Step& s = steps[step];
  if (s.groups < 0) {
    out = z;
    return;
  }
  const double* block = matrices.At(s.blocks);
  for (const std::vector<int>& members : group_sets[s.groups]) {
    const int m = static_cast<int>(members.size());
    const Eigen::Map<const Matrix> u(block, m, m);
    if (members.back() - members.front() + 1 == m) {  // consecutive states (a joint's)
      out.segment(members.front(), m).noalias() = u.transpose() * z.segment(members.front(), m);
    } else if (m <= kPadded2) {  // gathered on the stack: no allocation per group and step
      double gathered[kPadded2], product[kPadded2];
      for (int i = 0; i < m; ++i) gathered[i] = z[members[i]];
      Eigen::Map<Vector>(product, m).noalias() =
          u.transpose() * Eigen::Map<const Vector>(gathered, m);
      for (int i = 0; i < m; ++i) out[members[i]] = product[i];
    } else {
      out(members) = (u.transpose() * z(members)).eval();
    }
    block += m * m;
  }
}

// The flow of either kind behind the interface.
struct MagnusPropagator::Impl {
  virtual ~Impl() = default;
  virtual void Compute(int segment, int first, int end, double t0, double t1, Matrix& u) = 0;
};

namespace {

struct SmallPropagator final : MagnusPropagator::Impl {
  SmallPropagator(const HybridModel& model, const Trajectory& trajectory)
      : trajectory_(trajectory), flow_(model, trajectory, kPadded), n_(model.num_states()) {}
  void Compute(int segment, int first, int end, double t0, double t1, Matrix& u) override {
    u_.setIdentity();
    flow_.Step(trajectory_.segments[segment], first, end, t0, t1, u_);
    u = u_.topLeftCorner(n_, n_);
  }
  const Trajectory& trajectory_;
  MagnusFlow<PaddedMatrix> flow_;
  const int n_;
  PaddedMatrix u_;
};

struct BlockPropagator final : MagnusPropagator::Impl {
  BlockPropagator(const HybridModel& model, const Trajectory& trajectory)
      : trajectory_(trajectory), flow_(model, trajectory, /*keep=*/false), n_(model.num_states()) {}
  void Compute(int segment, int first, int end, double t0, double t1, Matrix& u) override {
    u.setIdentity(n_, n_);
    flow_.Regroup();  // each propagator from its own Jacobians alone, whatever came before
    flow_.Step(trajectory_.segments[segment], first, end, t0, t1, u);
    flow_.Flush(u);
  }
  const Trajectory& trajectory_;
  BlockMagnusFlow flow_;
  const int n_;
};

}  // namespace

MagnusPropagator::MagnusPropagator(const HybridModel& model, const Trajectory& trajectory) {
  if (model.num_states() <= kPadded) {
    impl_ = std::make_unique<SmallPropagator>(model, trajectory);
  } else {
    impl_ = std::make_unique<BlockPropagator>(model, trajectory);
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
