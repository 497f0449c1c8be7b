#include "nsprc/model/active_field.h"

namespace nsprc {

ActiveField::ActiveField(const HybridModel& model)
    : model_(model),
      free_(model.num_states()),
      normal_(model.num_states()),
      jacobian_(model.num_states(), model.num_states()),
      basis_(model.num_states(), model.num_walls()),
      projector_(model.num_states(), model.num_states()),
      normals_(model.num_states(), model.num_walls()) {}

void ActiveField::RefreshCache(const DiscreteState& d, const double* x) {
  if (cached_version_ == model_.parameter_version()) return;
  Vector grad(model_.num_states());
  for (int j = 0; j < model_.num_walls(); ++j) {
    model_.WallGradient(j, d, x, grad.data());
    const double norm = grad.norm();
    normals_.col(j) = norm > 0 ? Vector(grad / norm) : grad;
  }
  cached_version_ = model_.parameter_version();
  projector_mask_ = ~std::uint64_t{0};
}

const Vector& ActiveField::WallNormal(int j, const DiscreteState& d, const double* x) {
  RefreshCache(d, x);
  normal_ = normals_.col(j);
  return normal_;
}

double ActiveField::WallPush(int j, const DiscreteState& d, const double* x) {
  RefreshCache(d, x);
  model_.FreeField(d, x, free_.data());
  return normals_.col(j).dot(free_);
}

const Matrix& ActiveField::Projector(const DiscreteState& d, const double* x) {
  RefreshCache(d, x);
  std::uint64_t mask = 0;
  for (int j = 0; j < model_.num_walls(); ++j) mask |= std::uint64_t{d.Sliding(j)} << j;
  if (mask == projector_mask_) return projector_;
  // Gram-Schmidt over the active normals; a normal dependent on earlier ones adds nothing.
  const int n = model_.num_states();
  int rank = 0;
  for (int j = 0; j < model_.num_walls(); ++j) {
    if (!d.Sliding(j)) continue;
    Vector v = normals_.col(j);
    for (int i = 0; i < rank; ++i) v -= basis_.col(i).dot(v) * basis_.col(i);
    const double norm = v.norm();
    if (norm > 1e-12) basis_.col(rank++) = v / norm;
  }
  projector_.setIdentity(n, n);
  if (rank > 0) projector_.noalias() -= basis_.leftCols(rank) * basis_.leftCols(rank).transpose();
  projector_mask_ = mask;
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
