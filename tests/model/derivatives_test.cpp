// The derivatives the library takes by automatic differentiation (DF, dF/dp, grad g, grad c) agree
// with central finite differences of the values they differentiate, for every built-in model, at
// several states and in several discrete states (every branch of the piecewise fields).

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "models/registry.h"
#include "models/sns_hip/sns_hip.h"
#include "nsprc/model/active_field.h"
#include "test_util.h"

namespace nsprc {
namespace {

using testing::CentralStep;

constexpr double kEps = std::numeric_limits<double>::epsilon();

// A column-major rows x cols matrix function of a vector argument.
using VectorFunction = std::function<Vector(const Vector&)>;

// Central-difference Jacobian of `f` at `u` with steps `h` (one per component), and the matching
// error bound per entry. With h_j = cbrt(eps) s_j on the component's scale s_j the truncation
// error is h_j^2 |f'''| / 6 and the rounding error eps |f| / h_j; with the row's derivative scale
// r_i = |f_i| + sum_k |df_i/du_k| s_k taken as f''' ~ r_i / s_j^3 and f ~ r_i, both terms are
// eps^(2/3) r_i / s_j. The factor 8 covers the constants (1/6, the two evaluations, and the third
// derivative of exp(S v) and friends, which stays within a few r_i / s^3 at these states).
// Measured: the worst entry uses 6% of its bound, and a relative AD error of 1e-7 fails it.
struct FiniteDifference {
  Matrix jacobian;
  Matrix tolerance;
};

FiniteDifference CentralDifference(const VectorFunction& f, const Vector& u, const Vector& h) {
  const Vector f0 = f(u);
  const int rows = static_cast<int>(f0.size());
  const int cols = static_cast<int>(u.size());
  FiniteDifference out{Matrix(rows, cols), Matrix(rows, cols)};
  for (int j = 0; j < cols; ++j) {
    Vector plus = u, minus = u;
    plus[j] += h[j];
    minus[j] -= h[j];
    // Divide by the step actually taken (u + h rounds), not the nominal one.
    out.jacobian.col(j) = (f(plus) - f(minus)) / (plus[j] - minus[j]);
  }
  Vector row_scale = f0.cwiseAbs();
  const Vector scale = h / std::cbrt(kEps);
  for (int j = 0; j < cols; ++j) row_scale += out.jacobian.col(j).cwiseAbs() * scale[j];
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) {
      out.tolerance(i, j) = 8.0 * (h[j] * h[j] * row_scale[i] / (scale[j] * scale[j] * scale[j]) +
                                   kEps * row_scale[i] / h[j]);
    }
  }
  return out;
}

// State steps from the shared helper (states are all of order one in their units).
Vector StateSteps(const Vector& x) {
  Vector h(x.size());
  for (int i = 0; i < x.size(); ++i) h[i] = CentralStep(x[i]);
  return h;
}

// Parameter steps relative to each parameter: sns-hip spans L = 4.63e-4 H to tauh_max = 300 ms,
// so an absolute step would be a 1% change of L; zero parameters get a unit scale.
Vector ParameterSteps(const Vector& p) {
  Vector h(p.size());
  for (int i = 0; i < p.size(); ++i) h[i] = std::cbrt(kEps) * (p[i] != 0 ? std::abs(p[i]) : 1.0);
  return h;
}

void ExpectMatricesNear(const Matrix& actual, const FiniteDifference& expected,
                        const std::string& what) {
  ASSERT_EQ(actual.rows(), expected.jacobian.rows()) << what;
  ASSERT_EQ(actual.cols(), expected.jacobian.cols()) << what;
  for (int j = 0; j < actual.cols(); ++j) {
    for (int i = 0; i < actual.rows(); ++i) {
      EXPECT_NEAR(actual(i, j), expected.jacobian(i, j), expected.tolerance(i, j))
          << what << " entry (" << i << ", " << j << ")";
    }
  }
}

std::string Describe(const DiscreteState& d) {
  std::string s = "side=";
  for (auto v : d.side) s += v > 0 ? '+' : '-';
  s += " sliding=";
  for (auto v : d.sliding) s += v ? '1' : '0';
  s += " choice=";
  for (auto v : d.choice) s += std::to_string(v);
  return s;
}

// Checks every AD derivative of `model` in discrete state `d` at `x` against finite differences.
void CheckDerivatives(const HybridModel& model, const DiscreteState& d, const Vector& x) {
  SCOPED_TRACE(model.name() + " " + Describe(d));
  const int n = model.num_states();
  const int m = model.num_parameters();

  Matrix dfdx(n, n);
  model.FreeJacobian(d, x.data(), dfdx.data());
  const auto field_of_x = [&](const Vector& u) {
    Vector f(n);
    model.FreeField(d, u.data(), f.data());
    return f;
  };
  ExpectMatricesNear(dfdx, CentralDifference(field_of_x, x, StateSteps(x)), "DF");

  Matrix dfdp(n, m);
  model.FreeParameterJacobian(d, x.data(), dfdp.data());
  const std::unique_ptr<HybridModel> perturbed = model.Clone();
  const auto field_of_p = [&](const Vector& p) {
    for (int i = 0; i < m; ++i) perturbed->SetParameter(model.spec().parameters[i].name, p[i]);
    Vector f(n);
    perturbed->FreeField(d, x.data(), f.data());
    return f;
  };
  ExpectMatricesNear(dfdp, CentralDifference(field_of_p, model.parameters(),
                                             ParameterSteps(model.parameters())),
                     "dF/dp");

  for (int k = 0; k < model.num_surfaces(); ++k) {
    Matrix grad(1, n);
    model.SurfaceGradient(k, d, x.data(), grad.data());
    const auto surface = [&](const Vector& u) {
      return Vector::Constant(1, model.Surface(k, d, u.data()));
    };
    ExpectMatricesNear(grad, CentralDifference(surface, x, StateSteps(x)),
                       "grad of surface " + model.spec().surfaces[k].name);
  }
  for (int j = 0; j < model.num_walls(); ++j) {
    Matrix grad(1, n);
    model.WallGradient(j, d, x.data(), grad.data());
    const auto wall = [&](const Vector& u) {
      return Vector::Constant(1, model.Wall(j, d, u.data()));
    };
    ExpectMatricesNear(grad, CentralDifference(wall, x, StateSteps(x)),
                       "grad of wall " + model.spec().walls[j].name);
  }

  // How parameters move the surfaces and walls.
  const auto set_parameters = [&](const Vector& p) {
    for (int i = 0; i < m; ++i) perturbed->SetParameter(model.spec().parameters[i].name, p[i]);
  };
  for (int k = 0; k < model.num_surfaces(); ++k) {
    Matrix grad(1, m);
    model.SurfaceParameterGradient(k, d, x.data(), grad.data());
    const auto surface = [&](const Vector& p) {
      set_parameters(p);
      return Vector::Constant(1, perturbed->Surface(k, d, x.data()));
    };
    ExpectMatricesNear(grad, CentralDifference(surface, model.parameters(),
                                               ParameterSteps(model.parameters())),
                       "dg/dp of surface " + model.spec().surfaces[k].name);
  }
  for (int j = 0; j < model.num_walls(); ++j) {
    Matrix grad(1, m);
    model.WallParameterGradient(j, d, x.data(), grad.data());
    const auto wall = [&](const Vector& p) {
      set_parameters(p);
      return Vector::Constant(1, perturbed->Wall(j, d, x.data()));
    };
    ExpectMatricesNear(grad, CentralDifference(wall, model.parameters(),
                                               ParameterSteps(model.parameters())),
                       "dc/dp of wall " + model.spec().walls[j].name);
  }
}

Vector MakeVector(std::initializer_list<double> values) {
  Vector v(static_cast<int>(values.size()));
  int i = 0;
  for (double value : values) v[i++] = value;
  return v;
}

TEST(DerivativesTest, SnsHipInEveryBranch) {
  auto model = MakeBuiltinModel("sns-hip");
  // The initial state; one flexed with U2 saturated; one extended with U1 inhibited.
  const std::vector<Vector> states = {
      model->InitialState(),
      MakeVector({-3.2, 0.6, -1.5, 12.0, 25.0, 0.3, 0.8}),
      MakeVector({8.0, -0.3, 2.0, -4.0, 15.0, 0.9, 0.1}),
  };
  for (const Vector& x : states) {
    const DiscreteState at_x = model->DiscreteAt(x);
    CheckDerivatives(*model, at_x, x);
    // Every pattern of sides selects every branch of clip, Gsyn, feedback and friction,
    // whichever side x itself is on (the field in sigma is defined beyond its region).
    for (int mask = 0; mask < (1 << model->num_surfaces()); ++mask) {
      DiscreteState d = at_x;
      for (int k = 0; k < model->num_surfaces(); ++k) d.side[k] = (mask >> k) & 1 ? 1 : -1;
      CheckDerivatives(*model, d, x);
    }
    DiscreteState sliding = at_x;
    sliding.sliding = {1, 0};
    CheckDerivatives(*model, sliding, x);
    DiscreteState omega_friction = at_x;
    omega_friction.choice[sns_hip::kFriction] = sns_hip::kFrictionOmega;
    CheckDerivatives(*model, omega_friction, x);
  }
}

TEST(DerivativesTest, SnsHipAwayFromDefaultParameters) {
  // Parameters changed by orders of magnitude, so no term hides behind a large default.
  auto model = MakeBuiltinModel("sns-hip");
  model->SetParameter("L", 0.05);
  model->SetParameter("S", 0.3);
  model->SetParameter("I_app", 1.5);
  model->SetParameter("gfb", 2.0);
  model->SetChoice("friction", "omega");
  const Vector x = MakeVector({0.4, 0.7, 0.9, 18.0, 3.0, 0.5, 0.6});
  CheckDerivatives(*model, model->DiscreteAt(x), x);
}

TEST(DerivativesTest, StuartLandau) {
  auto model = MakeBuiltinModel("stuart-landau");
  const std::vector<Vector> states = {model->InitialState(), MakeVector({1.3, -0.7}),
                                      MakeVector({-2.0, 3.5})};
  for (const Vector& x : states) {
    DiscreteState d = model->DiscreteAt(x);
    CheckDerivatives(*model, d, x);
    d.side[0] = -d.side[0];
    CheckDerivatives(*model, d, x);
  }
}

TEST(DerivativesTest, SquareWalls) {
  auto model = MakeBuiltinModel("square-walls");
  const std::vector<Vector> states = {model->InitialState(), MakeVector({0.3, -0.8}),
                                      MakeVector({-1.0, 1.0})};
  for (const Vector& x : states) {
    DiscreteState d = model->DiscreteAt(x);
    CheckDerivatives(*model, d, x);
    for (int j = 0; j < model->num_walls(); ++j) {
      DiscreteState sliding = d;
      sliding.sliding[j] = 1;
      CheckDerivatives(*model, sliding, x);
    }
  }
}

// The sliding field of square-walls on its right wall x <= 1 (c = 1 - x, inward normal (-1, 0)):
// F_free = (a x - w y, w x + a y), P = diag(0, 1).
class SquareWallsSlidingTest : public ::testing::Test {
 protected:
  SquareWallsSlidingTest()
      : model_(MakeBuiltinModel("square-walls")), field_(*model_), x_(MakeVector({1.0, 0.1})) {
    sliding_ = model_->DiscreteAt(x_);
    sliding_.sliding = {1, 0, 0, 0};
  }

  Matrix FreeJacobian() const {
    Matrix dfdx(2, 2);
    model_->FreeJacobian(sliding_, x_.data(), dfdx.data());
    return dfdx;
  }

  std::unique_ptr<HybridModel> model_;
  ActiveField field_;
  Vector x_;
  DiscreteState sliding_;
};

// The projector is built from a unit normal, so its entries are exact to a few roundings.
constexpr double kProjectionTolerance = 4 * kEps;

TEST_F(SquareWallsSlidingTest, WallPushAndNormal) {
  const Vector normal = field_.WallNormal(0, sliding_, x_.data());
  EXPECT_NEAR(normal[0], -1.0, kProjectionTolerance);
  EXPECT_NEAR(normal[1], 0.0, kProjectionTolerance);
  // n . F = -(a * 1 - w * 0.1) = -(0.2 - 0.1): negative, the field pushes into the wall.
  EXPECT_NEAR(field_.WallPush(0, sliding_, x_.data()), -0.1, kProjectionTolerance);
}

TEST_F(SquareWallsSlidingTest, ProjectedFieldHasNoNormalComponent) {
  Vector f(2);
  field_.Field(sliding_, x_.data(), f.data());
  const Vector normal = field_.WallNormal(0, sliding_, x_.data());
  EXPECT_NEAR(normal.dot(f), 0.0, kProjectionTolerance);
  // The tangential component is the free one: w x + a y = 1 + 0.02.
  EXPECT_NEAR(f[1], 1.02, kProjectionTolerance);
}

TEST_F(SquareWallsSlidingTest, JacobianIsProjectedFreeJacobian) {
  Matrix projector(2, 2);
  projector << 0, 0, 0, 1;
  EXPECT_NEAR((field_.Projector(sliding_, x_.data()) - projector).norm(), 0.0,
              kProjectionTolerance);

  const Matrix free = FreeJacobian();
  Matrix jacobian(2, 2);
  field_.Jacobian(sliding_, x_.data(), jacobian.data());
  Matrix adjoint(2, 2);
  field_.AdjointJacobian(sliding_, x_.data(), adjoint.data());
  const Matrix expected_jacobian = projector * free;
  const Matrix expected_adjoint = projector * free * projector;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 2; ++i) {
      // Entries are a and w (order one) times exact 0s and 1s, up to a rounding each.
      EXPECT_NEAR(jacobian(i, j), expected_jacobian(i, j), kProjectionTolerance)
          << "P DF entry (" << i << ", " << j << ")";
      EXPECT_NEAR(adjoint(i, j), expected_adjoint(i, j), kProjectionTolerance)
          << "P DF P entry (" << i << ", " << j << ")";
    }
  }
  // Written out: P DF = [0 0; w a], P DF P = [0 0; 0 a].
  EXPECT_NEAR(jacobian(1, 0), 1.0, kProjectionTolerance);
  EXPECT_NEAR(adjoint(1, 0), 0.0, kProjectionTolerance);
  EXPECT_NEAR(adjoint(1, 1), 0.2, kProjectionTolerance);
}

TEST_F(SquareWallsSlidingTest, JacobianMatchesFiniteDifferenceOfProjectedField) {
  // The wall is affine, so P is constant and DF_slide is exactly the derivative of P F_free.
  Matrix jacobian(2, 2);
  field_.Jacobian(sliding_, x_.data(), jacobian.data());
  const auto projected = [&](const Vector& u) {
    Vector f(2);
    field_.Field(sliding_, u.data(), f.data());
    return f;
  };
  ExpectMatricesNear(jacobian, CentralDifference(projected, x_, StateSteps(x_)), "P DF");
}

TEST_F(SquareWallsSlidingTest, CornerAndParallelWalls) {
  // Sliding into the corner on the right and top walls leaves no direction to move in.
  DiscreteState corner = sliding_;
  corner.sliding = {1, 1, 0, 0};
  const Vector at_corner = MakeVector({1.0, 1.0});
  Vector f(2);
  field_.Field(corner, at_corner.data(), f.data());
  EXPECT_NEAR(f.norm(), 0.0, kProjectionTolerance);

  // The left wall's normal is parallel to the right one's: it adds nothing to the projector.
  DiscreteState parallel = sliding_;
  parallel.sliding = {1, 0, 1, 0};
  const Matrix& projector = field_.Projector(parallel, x_.data());
  EXPECT_NEAR(projector(0, 0), 0.0, kProjectionTolerance);
  EXPECT_NEAR(projector(1, 1), 1.0, kProjectionTolerance);
  EXPECT_NEAR(projector(0, 1), 0.0, kProjectionTolerance);
}

TEST_F(SquareWallsSlidingTest, NoSlidingLeavesTheFreeField) {
  DiscreteState free_state = sliding_;
  free_state.sliding = {0, 0, 0, 0};
  Vector f(2), f_free(2);
  field_.Field(free_state, x_.data(), f.data());
  model_->FreeField(free_state, x_.data(), f_free.data());
  // No projection is applied at all, so the values are identical.
  EXPECT_EQ(f[0], f_free[0]);
  EXPECT_EQ(f[1], f_free[1]);
}

}  // namespace
}  // namespace nsprc
