// The saltation matrix against finite differences of the flow map across a surface.

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "models/registry.h"
#include "models/sns_hip/sns_hip.h"
#include "nsprc/sim/saltation.h"
#include "nsprc/sim/simulate.h"
#include "sim/test_models.h"

namespace nsprc {
namespace {

// Flow map x0 -> x(t_end) with a fresh simulation.
Vector Flow(const HybridModel& model, const Vector& x0, double t0, double t_end,
            const SimulationOptions& options) {
  const SimulationResult r = Simulate(model, x0, t0, t_end, options);
  EXPECT_TRUE(r.ok()) << r.message;
  return r.final_state;
}

Matrix FlowJacobianByDifferences(const HybridModel& model, const Vector& x0, double t0,
                                 double t_end, const SimulationOptions& options,
                                 const Vector& steps) {
  const int n = model.num_states();
  Matrix jac(n, n);
  for (int i = 0; i < n; ++i) {
    Vector plus = x0, minus = x0;
    plus[i] += steps[i];
    minus[i] -= steps[i];
    jac.col(i) = (Flow(model, plus, t0, t_end, options) - Flow(model, minus, t0, t_end, options)) /
                 (2 * steps[i]);
  }
  return jac;
}

TEST(Saltation, EqualsTheFlowMapDerivativeForConstantFields) {
  auto model = testing::Make<testing::ConstantFieldsAcrossCurve>();
  const Vector x0 = model->InitialState();
  const SimulationResult r = Simulate(*model, x0, 0.0, 1.0);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.trajectory.events.size(), 1u);
  const Matrix s = SaltationMatrix(r.trajectory.events[0]);
  // The flows are translations, so D(flow) = S exactly; the central difference of a map that is
  // smooth on the crossing side has O(h^2) error, and the crossing time is located to ~1e-12.
  const Vector steps = Vector::Constant(2, 1e-5);
  const Matrix fd = FlowJacobianByDifferences(*model, x0, 0.0, 1.0, {}, steps);
  EXPECT_LT((fd - s).cwiseAbs().maxCoeff(), 1e-6) << "S =\n" << s << "\nFD =\n" << fd;
  // A non-trivial jump: S differs from the identity.
  EXPECT_GT((s - Matrix::Identity(2, 2)).norm(), 0.5);
}

// On the real model: across theta = theta_flx, D(flow over [tc - d, tc + d]) equals
// exp(J+ d) S exp(J- d) up to O(d^2) terms from the Jacobians varying along the path.
TEST(Saltation, MatchesTheFlowMapOfSnsHipAcrossTheFlexionSurface) {
  auto model = MakeBuiltinModel("sns-hip");
  const SimulationResult warm = Simulate(*model, model->InitialState(), 0.0, 1500.0);
  ASSERT_TRUE(warm.ok()) << warm.message;
  const Event* crossing = nullptr;
  for (const Event& e : warm.trajectory.events) {
    if (e.kind == EventKind::kCrossing && e.index == sns_hip::kFlexion && e.t > 1000) {
      crossing = &e;
      break;
    }
  }
  ASSERT_NE(crossing, nullptr);
  const double delta = 1e-3;  // ms; no other event this close (checked below)
  for (const Event& e : warm.trajectory.events) {
    if (&e != crossing) {
      ASSERT_GT(std::abs(e.t - crossing->t), 2 * delta);
    }
  }
  const double t0 = crossing->t - delta, t1 = crossing->t + delta;
  // Start of the window from the dense output of the stored run.
  Vector x0(model->num_states());
  warm.trajectory.dense.Evaluate(t0, x0.data());

  const int n = model->num_states();
  Matrix j_minus(n, n), j_plus(n, n);
  model->FreeJacobian(crossing->before, crossing->x.data(), j_minus.data());
  model->FreeJacobian(crossing->after, crossing->x.data(), j_plus.data());
  const Matrix predicted =
      (j_plus * delta).exp() * SaltationMatrix(*crossing) * (j_minus * delta).exp();

  // Relative steps per state (the states span many scales), small enough to keep the crossing.
  const Vector steps = (1e-6 * (x0.cwiseAbs().array() + 1e-2)).matrix();
  const Matrix fd = FlowJacobianByDifferences(*model, x0, t0, t1, {}, steps);
  // Tolerance: O(delta^2 |J|^2) ~ 1e-6 relative to |S| from the frozen Jacobians, plus the
  // difference quotient's error (rtol / step ~ 1e-4 of the smallest steps) for each column.
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) {
      EXPECT_NEAR(fd(i, k), predicted(i, k), 1e-3 * (1 + std::abs(predicted(i, k))))
          << "entry (" << i << ", " << k << ")";
    }
  }
  // The jump is visible: the flow-map derivative is far from the smooth-flow prediction.
  const Matrix smooth = (j_plus * delta).exp() * (j_minus * delta).exp();
  EXPECT_GT((fd - smooth).cwiseAbs().maxCoeff(), 1e-2);
}

}  // namespace
}  // namespace nsprc
