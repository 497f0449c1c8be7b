#include "nsprc/model/active_field.h"

namespace nsprc {

ActiveField::ActiveField(const HybridModel& model)
    : model_(model),
      free_(model.num_states()),
      normal_(model.num_states()),
      jacobian_(model.num_states(), model.num_states()),
      basis_(model.num_states(), model.num_walls()),
      projector_(model.num_states(), model.num_states()) {}

const Vector& ActiveField::WallNormal(int j, const DiscreteState& d, const double* x) {
  model_.WallGradient(j, d, x, normal_.data());
  const double norm = normal_.norm();
  if (norm > 0) normal_ /= norm;
  return normal_;
}

double ActiveField::WallPush(int j, const DiscreteState& d, const double* x) {
  WallNormal(j, d, x);
  model_.FreeField(d, x, free_.data());
  return normal_.dot(free_);
}

const Matrix& ActiveField::Projector(const DiscreteState& d, const double* x) {
  // Gram-Schmidt over the active normals; a normal dependent on earlier ones adds nothing.
  const int n = model_.num_states();
  int rank = 0;
  for (int j = 0; j < model_.num_walls(); ++j) {
    if (!d.Sliding(j)) continue;
    Vector v = WallNormal(j, d, x);
    for (int i = 0; i < rank; ++i) v -= basis_.col(i).dot(v) * basis_.col(i);
    const double norm = v.norm();
    if (norm > 1e-12) basis_.col(rank++) = v / norm;
  }
  projector_.setIdentity(n, n);
  if (rank > 0) projector_.noalias() -= basis_.leftCols(rank) * basis_.leftCols(rank).transpose();
  return projector_;
}

void ActiveField::Field(const DiscreteState& d, const double* x, double* f) {
  model_.FreeField(d, x, f);
  if (!d.AnySliding()) return;
  const Matrix& p = Projector(d, x);
  Eigen::Map<Vector> out(f, model_.num_states());
  free_ = out;
  out.noalias() = p * free_;
}

void ActiveField::Jacobian(const DiscreteState& d, const double* x, double* dfdx) {
  const int n = model_.num_states();
  model_.FreeJacobian(d, x, dfdx);
  if (!d.AnySliding()) return;
  Eigen::Map<Matrix> out(dfdx, n, n);
  jacobian_ = out;
  out.noalias() = Projector(d, x) * jacobian_;
}

void ActiveField::AdjointJacobian(const DiscreteState& d, const double* x, double* dfdx) {
  const int n = model_.num_states();
  model_.FreeJacobian(d, x, dfdx);
  if (!d.AnySliding()) return;
  Eigen::Map<Matrix> out(dfdx, n, n);
  const Matrix& p = Projector(d, x);
  jacobian_.noalias() = out * p;
  out.noalias() = p * jacobian_;
}

}  // namespace nsprc
