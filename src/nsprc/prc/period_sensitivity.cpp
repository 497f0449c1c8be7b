#include "nsprc/prc/period_sensitivity.h"

#include <chrono>
#include <stdexcept>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/prc/event_jumps.h"
#include "nsprc/prc/parameter_forcing.h"
#include "nsprc/sim/linear_flow.h"
#include "nsprc/sim/saltation.h"

namespace nsprc {

void SensitivityOptions::Validate() const {
  ValidateFields(*this);
  accuracy.Validate();
}

int ParameterIndexOrThrow(const HybridModel& model, const std::string& name) {
  const int index = model.spec().ParameterIndex(name);
  if (index >= 0) return index;
  std::string known;
  for (const auto& p : model.spec().parameters) known += (known.empty() ? "" : ", ") + p.name;
  throw InputError("model " + model.name() + " has no parameter " + QuoteInput(name) +
                   " (parameters: " + known + ")");
}

PeriodSensitivities ComputePeriodSensitivities(const HybridModel& model, const LimitCycle& cycle,
                                               const Iprc& iprc, const std::vector<int>& parameters,
                                               const SensitivityOptions& options) {
  options.Validate();
  if (!cycle.ok()) throw std::logic_error("ComputePeriodSensitivities needs a stable cycle");
  if (!iprc.ok()) throw std::logic_error("ComputePeriodSensitivities needs a complete iPRC");
  for (int p : parameters) {
    if (p < 0 || p >= model.num_parameters()) {
      throw std::logic_error("parameter index out of range: " + std::to_string(p));
    }
  }
  const auto clock_start = std::chrono::steady_clock::now();
  const int n = model.num_states();
  const int m = static_cast<int>(parameters.size());
  const Trajectory& tr = cycle.trajectory;
  ParameterForcing forcing(model, parameters);
  ActiveField& active = forcing.active();

  // Backward in time, y = (z, q): dz/dt = -A^T z with A = P DF P, dq/dt = B^T z with B the
  // adjoint forcing, so that q(0) = -integral_0^T B^T z dt from q(T) = 0.
  Matrix a(n, n);
  LinearFlow flow(n + m, 1, options.accuracy,
                  [&](const DiscreteState& d, const double* x, double* out) {
                    Eigen::Map<Matrix> coefficient(out, n + m, n + m);
                    coefficient.setZero();
                    active.AdjointJacobian(d, x, a.data());
                    coefficient.topLeftCorner(n, n) = -a.transpose();
                    coefficient.bottomLeftCorner(m, n) = forcing.AdjointForcing(d, x).transpose();
                  },
                  AdjointTolerances(model.spec(), options.accuracy, n + m, 1, cycle.period));

  PeriodSensitivities result;
  Vector event_terms = Vector::Zero(m);
  Matrix y = Matrix::Zero(n + m, 1);
  y.topRows(n) = iprc.z0;  // z(T+) = z(0+)
  for (size_t s = tr.segments.size(); s-- > 0;) {
    const Segment& seg = tr.segments[s];
    const auto [first, end] = tr.EventsEnding(s);
    for (size_t e = end; e-- > first;) {
      const Event& event = tr.events[e];
      const Vector z_after = y.topRows(n);
      event_terms -= forcing.EventImpulse(event).transpose() * z_after;
      if (!event.at_jump) {
        // Where z drops its normal part (AdjointJump: z- = P S^T z+), the offset that u carried
        // along the walls or the switching surface slid along until now counts, through S: at a
        // liftoff (S = I) and equally where a reset or a jump ends the sliding (a reset off a
        // wall whose parameter moves it: dT/dh was 0 for -1).
        const double* x = event.StateBefore().data();
        const Vector z_jumped = SaltationMatrix(event).transpose() * z_after;
        event_terms -= forcing.WallOffset(event.before, x).transpose() * z_jumped;
        event_terms -= forcing.SurfaceOffset(event.before, x).transpose() * z_jumped;
      }
      y.topRows(n) = AdjointJump(event, z_after, active);
    }
    result.status = flow.Integrate(tr, static_cast<int>(s), seg.t_end, seg.t_begin, y);
    if (!result.ok()) {
      result.message = "period sensitivity sweep stopped in " +
                       DescribeSegment(tr, static_cast<int>(s)) + " " + flow.message();
      result.counters = flow.counters();
      result.seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
      return result;
    }
  }

  result.periodicity_error = (y.topRows(n) - iprc.z0).norm() / iprc.z0.norm();
  for (int c = 0; c < m; ++c) {
    PeriodSensitivity entry;
    entry.parameter = parameters[c];
    entry.integral = y(n + c, 0);
    entry.event_terms = event_terms[c];
    entry.dT_dp = entry.integral + entry.event_terms;
    entry.relative_effect = model.parameters()[parameters[c]] / cycle.period * entry.dT_dp;
    result.entries.push_back(entry);
  }
  result.counters = flow.counters();
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return result;
}

}  // namespace nsprc
