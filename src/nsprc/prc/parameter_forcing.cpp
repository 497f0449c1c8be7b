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
}

const Matrix& ParameterForcing::FieldDerivative(const DiscreteState& d, const double* x) {
  FreeDerivative(d, x);
  if (d.AnySliding()) {
    result_.noalias() = active_.Projector(d, x) * free_dp_;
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
  return result_;
}

Matrix ParameterForcing::EventImpulse(const Event& event) {
  Matrix impulse = Matrix::Zero(n_, size());
  // The field is continuous there: the time shift does not move u.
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
  return active_.WallNormal(wall, d, x).transpose() * free_dp_;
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
  return normal.transpose() * free_dp_;
}

Matrix ParameterForcing::SurfaceShift(int surface, const DiscreteState& d, const double* x) {
  model_.SurfaceParameterGradient(surface, d, x, full_grad_.data());
  Matrix shift(1, size());
  for (int c = 0; c < size(); ++c) shift(0, c) = full_grad_[parameters_[c]];
  return shift;
}

}  // namespace nsprc
