#include "nsprc/prc/adjoint_iprc.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <sstream>
#include <string>

#include "nsprc/model/active_field.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/prc/event_jumps.h"
#include "nsprc/prc/propagator_sweep.h"
#include "nsprc/sim/linear_flow.h"

namespace nsprc {
namespace {

// z at phase zero: the left eigenvector of the monodromy for the multiplier nearest 1,
// scaled so that z . F(x0) = 1. Where phase zero slides, its normal part is dropped: the
// monodromy carries a variation normal to what is slid along unchanged up to the first event
// that projects it, so its left eigenvector has a normal part the sweep never reproduces (the
// phase response to a kick off a wall or an attracting surface is only the tangential one).
Vector InitialAdjoint(const LimitCycle& cycle, ActiveField& active) {
  Eigen::EigenSolver<Matrix> eigen(cycle.monodromy.transpose());
  int best = 0;
  for (int i = 1; i < eigen.eigenvalues().size(); ++i) {
    if (std::abs(eigen.eigenvalues()[i] - 1.0) < std::abs(eigen.eigenvalues()[best] - 1.0))
      best = i;
  }
  Vector z = eigen.eigenvectors().col(best).real();
  active.ProjectAdjoint(cycle.discrete0, cycle.x0.data(), z);
  Vector f(z.size());
  active.Field(cycle.discrete0, cycle.x0.data(), f.data());
  return z / z.dot(f);
}

// The cubic on [t0, t1] with values z0, z1 and derivatives r0, r1 at its ends, appended to
// `record` as DenseOutput stores it: sum c_k (t - t1)^k.
void AppendHermite(double t0, const Vector& z0, const Vector& r0, double t1, const Vector& z1,
                   const Vector& r1, DenseOutput& record) {
  const double h = t1 - t0;
  const Vector d = (z0 - z1 + r1 * h) / (h * h);
  const Vector e = (r0 - r1) / h;
  Matrix c(z0.size(), 4);
  c.col(0) = z1;
  c.col(1) = r1;
  c.col(2) = 3 * d + e;
  c.col(3) = (e + 2 * d) / h;
  record.Append(t0, t1, 3, c.data());
}

// Puts the pieces of the backward sweep in ascending order and returns Iprc::segment_pieces;
// recorded[s]: how many pieces had been recorded once segment s was swept.
std::vector<int> AscendingSegmentPieces(DenseOutput& dense, const std::vector<int>& recorded) {
  dense.Reverse();
  const int total = dense.num_pieces();
  std::vector<int> pieces(recorded.size() + 1, total);
  for (size_t s = 0; s < recorded.size(); ++s) pieces[s] = total - recorded[s];
  return pieces;
}

}  // namespace

const char* Iprc::code() const {
  if (status != LinearFlowStatus::kOk) return ToString(status);
  if (!differentiable) return "not_differentiable";
  if (!normalization_ok()) return "normalization_failed";
  return periodicity_ok() ? "ok" : "periodicity_failed";
}

void Iprc::Evaluate(double t, int segment, double* z) const {
  if (!has_dense()) {
    throw std::logic_error("Iprc::Evaluate needs IprcOptions::record_dense and a complete sweep");
  }
  if (segment < 0 || segment + 1 >= static_cast<int>(segment_pieces.size())) {
    throw std::out_of_range("Iprc::Evaluate: no segment " + std::to_string(segment));
  }
  const int first = segment_pieces[segment], end = segment_pieces[segment + 1];
  t = std::clamp(t, dense.t_begin(first), dense.t_end(end - 1));
  dense.Evaluate(dense.FindPiece(t, first, end), t, z);
}

Vector Iprc::Evaluate(double t, int segment) const {
  Vector z(dense.dimension());
  Evaluate(t, segment, z.data());
  return z;
}

void IprcOptions::Validate() const {
  ValidateFields(*this);
  accuracy.Validate();
}

Iprc ComputeIprc(const HybridModel& model, const LimitCycle& cycle, const IprcOptions& options) {
  options.Validate();
  if (!cycle.ok()) throw std::logic_error("ComputeIprc needs a converged, stable cycle");
  const auto clock_start = std::chrono::steady_clock::now();
  const int n = model.num_states();
  const Trajectory& tr = cycle.trajectory;
  const double period = cycle.period;
  ActiveField active(model);
  Iprc result;
  result.z0 = InitialAdjoint(cycle, active);
  result.trivial_multiplier_error = cycle.trivial_multiplier_error;
  const double gap = 1.0 - cycle.LargestNontrivialMultiplier();  // NaN for one state: no other
  result.eigenvector_error = gap > 0 ? cycle.trivial_multiplier_error / gap : 0.0;
  result.normalization_tolerance = options.accuracy.InvariantTolerance();

  // Along the monodromy's own step propagators when the cycle kept them for this model and
  // accuracy (several times cheaper); else, and for a dense z(t), dz/dt = -A^T z integrated with
  // A = P DF P (= DF off the walls).
  std::unique_ptr<PropagatorSweep> stored;
  if ((!options.record_dense || options.coarse_dense) && cycle.propagators &&
      cycle.propagators->HoldFor(model, options.accuracy)) {
    stored = std::make_unique<PropagatorSweep>(model, cycle);
  }
  Matrix a(n, n);
  std::unique_ptr<LinearFlow> flow;
  if (!stored) {
    flow = std::make_unique<LinearFlow>(
        n, 1, options.accuracy,
        [&](const DiscreteState& d, const double* x, double* out) {
          active.AdjointJacobian(d, x, a.data());
          Eigen::Map<Matrix>(out, n, n) = -a.transpose();
        },
        AdjointTolerances(model.spec(), options.accuracy, n, 1, cycle.period));
  }

  // Samples are collected backward in time and reversed at the end; at an event the after-side
  // comes first going backward, so the before-side comes first once reversed.
  std::vector<IprcSample> backward;
  Vector field(n), x(n);
  auto add = [&](double t, const Vector& z, int event, const Vector& f) {
    backward.push_back({t, z, event});
    // NaN sticks (std::max would drop it): a z that is not finite is never normalised.
    const double error = std::abs(z.dot(f) - 1.0);
    result.max_normalization_error = std::isnan(error) || std::isnan(result.max_normalization_error)
                                         ? std::numeric_limits<double>::quiet_NaN()
                                         : std::max(result.max_normalization_error, error);
  };

  // The dense z is recorded in the sweep's order, descending in t, and reversed at the end.
  DenseOutput* record = options.record_dense ? &result.dense : nullptr;
  if (record) result.dense = DenseOutput(n);
  std::vector<int> recorded(record ? tr.segments.size() : 0, 0);

  Vector z = result.z0;  // z(T+) = z(0+) by periodicity
  for (size_t s = tr.segments.size(); s-- > 0;) {
    const Segment& seg = tr.segments[s];
    // Events at the end of this segment, latest first.
    const auto [first, end] = tr.EventsEnding(s);
    for (size_t e = end; e-- > first;) {
      const Event& event = tr.events[e];
      add(event.t, z, static_cast<int>(e), event.field_after);
      z = AdjointJump(event, z, active);
      add(event.t, z, static_cast<int>(e), event.field_before);
    }
    // Output phases strictly inside the segment, descending.
    std::vector<double> times;
    for (int i = options.phases - 1; i >= 0; --i) {
      const double t = period * i / options.phases;
      if (t > seg.t_begin && t < seg.t_end) times.push_back(t);
    }
    const auto observe = [&](double t, const Vector& value) {
      const int piece = tr.dense.FindPiece(t, seg.first_piece, seg.end_piece);
      tr.dense.Evaluate(piece, t, x.data());
      active.Field(seg.discrete, x.data(), field.data());
      add(t, value, -1, field);
      if (seg.discrete.SlidingOnSurface()) {
        const Vector jump = active.Filippov(seg.discrete, x.data()).Jump();
        result.max_sliding_constraint =
            std::max(result.max_sliding_constraint,
                     std::abs(value.dot(jump)) / std::max(value.norm() * jump.norm(), 1e-300));
      }
    };
    if (stored) {
      // Cubic Hermite pieces from z and dz/dt = -A^T z at each step's ends (descending in t).
      Vector later_z, later_rate, rate(n);
      double later_t = 0.0;
      const auto hermite = [&](double t, const Vector& value) {
        const int piece = tr.dense.FindPiece(t, seg.first_piece, seg.end_piece);
        tr.dense.Evaluate(piece, t, x.data());
        active.AdjointJacobian(seg.discrete, x.data(), a.data());
        rate.noalias() = -a.transpose() * value;
        if (later_z.size() > 0 && later_t > t) {
          AppendHermite(t, value, rate, later_t, later_z, later_rate, *record);
        }
        later_t = t;
        later_z = value;
        later_rate = rate;
      };
      stored->Sweep(static_cast<int>(s), z, times, observe,
                    record ? PropagatorSweep::Observer(hermite) : PropagatorSweep::Observer());
    } else {
      Matrix zm = z;
      result.status =
          flow->Integrate(tr, static_cast<int>(s), seg.t_end, seg.t_begin, zm, times,
                          [&](double t, const Matrix& value) { observe(t, value.col(0)); }, record);
      if (result.status != LinearFlowStatus::kOk) {
        result.message = "adjoint sweep stopped in " + DescribeSegment(tr, static_cast<int>(s)) +
                         " " + flow->message();
        break;
      }
      z = zm.col(0);
    }
    if (record) {
      // A segment of zero length (the restart after the event at t = period) has no steps:
      // one constant piece, so that every segment can be evaluated.
      if (seg.t_begin == seg.t_end) record->Append(seg.t_begin, seg.t_end, 0, z.data());
      recorded[s] = record->num_pieces();
    }
  }
  if (result.status == LinearFlowStatus::kOk) {
    // z(0+) after one full backward sweep: must reproduce z0.
    active.Field(cycle.discrete0, cycle.x0.data(), field.data());
    add(0.0, z, -1, field);
    result.periodicity_error = (z - result.z0).norm() / result.z0.norm();
    result.differentiable = cycle.coincident_events.empty();
    // One message, for the failure code() names (in its order).
    if (!result.differentiable) {
      result.message = cycle.coincident_events +
                       " change the flow at one instant, both met by it: the phase response "
                       "is not differentiable there (a perturbation that lets one come first and "
                       "one that lets the other come first shift the phase differently), so the "
                       "cycle has no iPRC; its samples are one side's";
    } else if (!result.normalization_ok()) {
      result.message = "max |z . F - 1| = " + FormatNumber(result.max_normalization_error) +
                       " exceeds the tolerance " + FormatNumber(result.normalization_tolerance) +
                       ": the iPRC is not normalised along the cycle (z . F is conserved, so the "
                       "cycle or its monodromy is not accurate)";
    } else if (!result.periodicity_ok()) {
      result.message = "z after one backward sweep differs from z0 by " +
                       FormatNumber(result.periodicity_error) + " of |z0|, beyond " +
                       FormatNumber(result.normalization_tolerance) +
                       ": the cycle or its monodromy is not accurate";
    }
    if (!result.conditioning_ok()) {
      std::ostringstream w;
      w.precision(2);
      w << "the cycle contracts by only 1 - |mu| = " << gap << " per period: z0, the monodromy's "
        << "left eigenvector, may be uncertain by up to " << result.eigenvector_error
        << " (the monodromy's error over that gap; reached near a bifurcation, far from it "
           "between weakly coupled identical instances): nsprc compare tells";
      result.warning = w.str();
    }
    if (record) result.segment_pieces = AscendingSegmentPieces(result.dense, recorded);
  } else {
    result.dense = DenseOutput();  // a partial z(t) is not kept
  }

  result.samples.assign(backward.rbegin(), backward.rend());
  if (flow) result.counters = flow->counters();  // the stored sweep integrates nothing
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return result;
}

}  // namespace nsprc
