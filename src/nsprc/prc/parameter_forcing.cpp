#include "nsprc/prc/parameter_forcing.h"

#include <Eigen/Dense>

namespace nsprc {

ParameterForcing::ParameterForcing(const HybridModel& model, std::vector<int> parameters)
    : model_(model),
      parameters_(std::move(parameters)),
      n_(model.num_states()),
      m_(model.num_parameters()),
      active_(model),
      full_dp_(n_, m_),
      free_dp_(n_, size()),
      jacobian_(n_, n_),
      result_(n_, size()),
      full_grad_(m_) {}

void ParameterForcing::FreeDerivative(const DiscreteState& d, const double* x) {
  if (d.SlidingOnSurface()) {
    active_.FilippovParameterJacobian(d, x, full_dp_.data());
  } else {
    model_.FreeParameterJacobian(d, x, full_dp_.data());
  }
  for (int c = 0; c < size(); ++c) free_dp_.col(c) = full_dp_.col(parameters_[c]);
  if (!d.SlidingOnSurface()) return;
  // A parameter that tilts the surface moves the sliding mix a = q- / (q- - q+) through
  // q+- = n . F+-: da/dp gains (q- dn . F+ - q+ dn . F-) / (q- - q+)^2 along d = F+ - F-.
  const Matrix& dn = SurfaceNormalChange(d.filippov, d, x);
  if (dn.isZero()) return;
  const ActiveField::FilippovSides& s = active_.Filippov(d, x);
  const double gap = s.rate_minus - s.rate_plus;
  for (int c = 0; c < size(); ++c) {
    const double da =
        (s.rate_minus * dn.col(c).dot(s.plus) - s.rate_plus * dn.col(c).dot(s.minus)) / (gap * gap);
    free_dp_.col(c) += da * s.Jump();
  }
}

const Matrix& ParameterForcing::FieldDerivative(const DiscreteState& d, const double* x) {
  FreeDerivative(d, x);
  if (d.AnySliding()) {
    result_.noalias() = active_.Projector(d, x) * free_dp_;
    AddProjectorChange(d, x, result_);
  } else {
    result_ = free_dp_;
  }
  return result_;
}

const Matrix& ParameterForcing::AdjointForcing(const DiscreteState& d, const double* x) {
  if (d.SlidingOnSurface()) {
    FieldDerivative(d, x);
    result_.noalias() += active_.FilippovAdjointColumn(d, x) * SurfaceShift(d.filippov, d, x);
    return result_;
  }
  if (!d.AnySliding()) return FieldDerivative(d, x);
  FreeDerivative(d, x);
  model_.FreeJacobian(d, x, jacobian_.data());
  free_dp_.noalias() += jacobian_ * WallOffset(d, x);
  result_.noalias() = active_.Projector(d, x) * free_dp_;
  AddProjectorChange(d, x, result_);
  return result_;
}

// P = I - N (N^T N)^-1 N^T for the sliding walls' normals N (affine walls: constant in x, but
// a parameter may tilt them). dP = -(dN G N^T + N G dN^T - N G (dN^T N + N^T dN) G N^T), G the
// inverse of N^T N.
void ParameterForcing::AddProjectorChange(const DiscreteState& d, const double* x, Matrix& out) {
  std::vector<int> walls;
  bool tilted = false;
  for (int j = 0; j < model_.num_walls(); ++j) {
    if (!d.Sliding(j)) continue;
    walls.push_back(j);
    tilted = tilted || !NormalChange(j, d, x).isZero();
  }
  if (!tilted) return;  // the usual case: parameters that only shift walls
  const int k = static_cast<int>(walls.size());
  Matrix normals(n_, k);
  for (int i = 0; i < k; ++i) model_.WallGradient(walls[i], d, x, normals.col(i).data());
  Vector field(n_);
  model_.FreeField(d, x, field.data());
  const Matrix gram_inverse = (normals.transpose() * normals).inverse();
  Matrix dn(n_, k);
  for (int c = 0; c < size(); ++c) {
    for (int i = 0; i < k; ++i) dn.col(i) = normal_change_[walls[i]].col(c);
    if (dn.isZero()) continue;
    const Matrix change = dn * gram_inverse * normals.transpose() +
                          normals * gram_inverse * dn.transpose() -
                          normals * gram_inverse *
                              (dn.transpose() * normals + normals.transpose() * dn) *
                              gram_inverse * normals.transpose();
    out.col(c).noalias() -= change * field;
  }
}

// d(grad f)/dp for the chosen parameters (n x size, not normalised) of wall j's c or surface k's
// g, once each: the gradient of df/dp, exact from differences at unit steps since f is affine in
// x (so it is the same anywhere).
const Matrix& ParameterForcing::GradientChange(std::vector<Matrix>& cache, int count, int index,
                                               ParameterGradient gradient, const DiscreteState& d,
                                               const double* x) {
  if (cache.empty()) cache.resize(count);
  Matrix& change = cache[index];
  if (change.size() > 0) return change;
  change.setZero(n_, size());
  Vector at_x(m_), shifted(n_);
  (model_.*gradient)(index, d, x, at_x.data());
  for (int s = 0; s < n_; ++s) {
    shifted = Eigen::Map<const Vector>(x, n_);
    shifted[s] += 1.0;
    (model_.*gradient)(index, d, shifted.data(), full_grad_.data());
    for (int c = 0; c < size(); ++c) {
      change(s, c) = full_grad_[parameters_[c]] - at_x[parameters_[c]];
    }
  }
  return change;
}

const Matrix& ParameterForcing::NormalChange(int wall, const DiscreteState& d, const double* x) {
  return GradientChange(normal_change_, model_.num_walls(), wall,
                        &HybridModel::WallParameterGradient, d, x);
}

const Matrix& ParameterForcing::SurfaceNormalChange(int surface, const DiscreteState& d,
                                                    const double* x) {
  return GradientChange(surface_normal_change_, model_.num_surfaces(), surface,
                        &HybridModel::SurfaceParameterGradient, d, x);
}

Matrix ParameterForcing::EventImpulse(const Event& event) {
  Matrix impulse = Matrix::Zero(n_, size());
  // The field is continuous there (or, at_jump, the jump's own impulse carries its change): the
  // time shift does not move u.
  if (event.kind == EventKind::kLiftoff || event.kind == EventKind::kSurfaceExit) return impulse;
  const DiscreteState& d = event.before;
  const double* x = event.StateBefore().data();
  if (event.AtSurface()) {
    model_.SurfaceParameterGradient(event.index, d, x, full_grad_.data());
  } else {
    model_.WallParameterGradient(event.index, d, x, full_grad_.data());
  }
  // The integrator refuses grazing events, so n . F- is bounded away from zero here.
  const double rate = event.normal.dot(event.field_before);
  if (event.IsReset()) {
    // b_p = dR/dp + (F+ - DR F-) (dh/dp) / (n . F-)
    model_.ResetParameterJacobian(event.index, d, x, full_dp_.data());
    const Vector jump =
        (event.field_after - event.reset_jacobian * event.field_before) / rate;
    for (int c = 0; c < size(); ++c) {
      impulse.col(c) = full_dp_.col(parameters_[c]) + jump * full_grad_[parameters_[c]];
    }
    return impulse;
  }
  const Vector jump = (event.field_after - event.field_before) / rate;
  for (int c = 0; c < size(); ++c) impulse.col(c) = jump * full_grad_[parameters_[c]];
  return impulse;
}

Matrix ParameterForcing::WallOffset(const DiscreteState& d, const double* x) {
  std::vector<int> walls;
  for (int j = 0; j < model_.num_walls(); ++j) {
    if (d.Sliding(j)) walls.push_back(j);
  }
  Matrix offset = Matrix::Zero(n_, size());
  if (walls.empty()) return offset;
  const int k = static_cast<int>(walls.size());
  Matrix g(n_, k), cp(k, size());
  for (int i = 0; i < k; ++i) {
    model_.WallGradient(walls[i], d, x, g.col(i).data());
    model_.WallParameterGradient(walls[i], d, x, full_grad_.data());
    for (int c = 0; c < size(); ++c) cp(i, c) = full_grad_[parameters_[c]];
  }
  // The smallest displacement that keeps every sliding wall satisfied: G^T w = -c_p.
  offset.noalias() = -g * (g.transpose() * g).completeOrthogonalDecomposition().solve(cp);
  return offset;
}

Matrix ParameterForcing::LiftoffShift(int wall, const DiscreteState& d, const double* x) {
  FreeDerivative(d, x);
  Matrix shift = active_.WallNormal(wall, d, x).transpose() * free_dp_;
  // A parameter that tilts the wall turns n = grad c / |grad c| too; where n . F_free = 0 the
  // change of 1 / |grad c| drops out, leaving (d grad c/dp) . F_free / |grad c|.
  const Matrix& tilt = NormalChange(wall, d, x);
  if (!tilt.isZero()) {
    Vector free(n_), grad(n_);
    model_.FreeField(d, x, free.data());
    model_.WallGradient(wall, d, x, grad.data());
    shift += free.transpose() * tilt / grad.norm();
  }
  return shift;
}

Matrix ParameterForcing::SurfaceOffset(const DiscreteState& d, const double* x) {
  if (!d.SlidingOnSurface()) return Matrix::Zero(n_, size());
  const Matrix shift = SurfaceShift(d.filippov, d, x);
  const ActiveField::FilippovSides& s = active_.Filippov(d, x);
  const Vector jump = s.Jump();
  return -jump * shift / s.normal.dot(jump);
}

Matrix ParameterForcing::SlidingExitShift(int surface, int side, const DiscreteState& d,
                                          const double* x) {
  const Vector normal = active_.Filippov(d, x).normal;
  DiscreteState leaving = d;
  leaving.filippov = -1;
  leaving.side[surface] = static_cast<int8_t>(side);
  FreeDerivative(leaving, x);
  Matrix shift = normal.transpose() * free_dp_;
  // A tilted surface moves the exit condition n . F_side = 0 by dn/dp . F_side too.
  const Matrix& dn = SurfaceNormalChange(surface, d, x);
  if (!dn.isZero()) {
    Vector field(n_);
    model_.FreeField(leaving, x, field.data());
    shift.noalias() += field.transpose() * dn;
  }
  return shift;
}

Matrix ParameterForcing::SurfaceShift(int surface, const DiscreteState& d, const double* x) {
  model_.SurfaceParameterGradient(surface, d, x, full_grad_.data());
  Matrix shift(1, size());
  for (int c = 0; c < size(); ++c) shift(0, c) = full_grad_[parameters_[c]];
  return shift;
}

}  // namespace nsprc
