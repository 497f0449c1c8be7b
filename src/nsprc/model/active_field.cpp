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
  basis_mask_ = projector_mask_ = ~std::uint64_t{0};
}

void ActiveField::RefreshBasis(const DiscreteState& d, const double* x) {
  RefreshCache(d, x);
  std::uint64_t mask = 0;
  for (int j = 0; j < model_.num_walls(); ++j) mask |= std::uint64_t{d.Sliding(j)} << j;
  if (mask == basis_mask_) return;
  // Gram-Schmidt over the active normals; a normal dependent on earlier ones adds nothing.
  int rank = 0;
  for (int j = 0; j < model_.num_walls(); ++j) {
    if (!d.Sliding(j)) continue;
    Vector v = normals_.col(j);
    for (int i = 0; i < rank; ++i) v -= basis_.col(i).dot(v) * basis_.col(i);
    const double norm = v.norm();
    if (norm > 1e-12) basis_.col(rank++) = v / norm;
  }
  sliding_rank_ = rank;
  basis_mask_ = mask;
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

void ActiveField::SlidingWallPushes(const DiscreteState& d, const double* x, double* push) {
  if (!d.AnySliding()) return;
  RefreshCache(d, x);
  model_.FreeField(d, x, free_.data());
  for (int j = 0; j < model_.num_walls(); ++j) {
    if (d.Sliding(j)) push[j] = normals_.col(j).dot(free_);
  }
}

const Matrix& ActiveField::Projector(const DiscreteState& d, const double* x) {
  RefreshBasis(d, x);
  if (basis_mask_ == projector_mask_) return projector_;
  const int n = model_.num_states();
  const auto b = basis_.leftCols(sliding_rank_);
  projector_.setIdentity(n, n);
  projector_.noalias() -= b * b.transpose();
  projector_mask_ = basis_mask_;
  return projector_;
}

void ActiveField::Field(const DiscreteState& d, const double* x, double* f) {
  model_.FreeField(d, x, f);
  if (!d.AnySliding()) return;
  RefreshBasis(d, x);
  const auto b = basis_.leftCols(sliding_rank_);
  Eigen::Map<Vector> out(f, model_.num_states());
  out -= b * (b.transpose() * out);
}

void ActiveField::Jacobian(const DiscreteState& d, const double* x, double* dfdx) {
  const int n = model_.num_states();
  model_.FreeJacobian(d, x, dfdx);
  if (!d.AnySliding()) return;
  RefreshBasis(d, x);
  const auto b = basis_.leftCols(sliding_rank_);
  Eigen::Map<Matrix> out(dfdx, n, n);
  work_.noalias() = b.transpose() * out;  // P J = J - B (B^T J)
  out.noalias() -= b * work_;
}

void ActiveField::AdjointJacobian(const DiscreteState& d, const double* x, double* dfdx) {
  const int n = model_.num_states();
  Jacobian(d, x, dfdx);
  if (!d.AnySliding()) return;
  const auto b = basis_.leftCols(sliding_rank_);
  Eigen::Map<Matrix> out(dfdx, n, n);
  work_.noalias() = out * b;  // (P J) P = P J - (P J B) B^T
  out.noalias() -= work_ * b.transpose();
}

}  // namespace nsprc
