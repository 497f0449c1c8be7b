#include "nsprc/model/active_field.h"

#include <algorithm>

namespace nsprc {

ActiveField::ActiveField(const HybridModel& model)
    : model_(model),
      free_(model.num_states()),
      normal_(model.num_states()),
      jacobian_(model.num_states(), model.num_states()),
      basis_(model.num_states(), model.num_walls()),
      projector_(model.num_states(), model.num_states()),
      normals_(model.num_states(), model.num_walls()),
      normal_rows_(model.num_walls()) {}

void ActiveField::RefreshCache(const DiscreteState& d, const double* x) {
  if (cached_version_ == model_.parameter_version()) return;
  Vector grad(model_.num_states());
  for (int j = 0; j < model_.num_walls(); ++j) {
    model_.WallGradient(j, d, x, grad.data());
    const double norm = grad.norm();
    normals_.col(j) = norm > 0 ? Vector(grad / norm) : grad;
    normal_rows_[j].clear();
    for (int i = 0; i < grad.size(); ++i) {
      if (normals_(i, j) != 0) normal_rows_[j].push_back(i);
    }
  }
  cached_version_ = model_.parameter_version();
  basis_valid_ = false;
}

void ActiveField::RefreshBasis(const DiscreteState& d, const double* x) {
  RefreshCache(d, x);
  if (basis_valid_ && d.sliding == basis_walls_) return;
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
  basis_walls_ = d.sliding;
  basis_valid_ = true;
  ++basis_generation_;
  basis_rows_.clear();
  for (int i = 0; i < basis_.rows(); ++i) {
    if ((basis_.row(i).head(rank).array() != 0).any()) basis_rows_.push_back(i);
  }
  basis_block_ = basis_(basis_rows_, Eigen::seqN(0, rank));
}

const Vector& ActiveField::WallNormal(int j, const DiscreteState& d, const double* x) {
  RefreshCache(d, x);
  normal_ = normals_.col(j);
  return normal_;
}

double ActiveField::WallPush(int j, const DiscreteState& d, const double* x) {
  RefreshCache(d, x);
  const std::vector<int>& rows = normal_rows_[j];
  free_rows_.resize(rows.size());
  model_.FreeFieldRows(d, x, rows, free_rows_.data());
  // The rows in place, zeros elsewhere: the dot product sums in the order it always has.
  free_.setZero();
  for (size_t i = 0; i < rows.size(); ++i) free_[rows[i]] = free_rows_[i];
  return normals_.col(j).dot(free_);
}

void ActiveField::SlidingWallPushes(const DiscreteState& d, const double* x, double* push) {
  for (int j = 0; j < model_.num_walls(); ++j) {
    if (d.Sliding(j)) push[j] = WallPush(j, d, x);
  }
}

const Matrix& ActiveField::Projector(const DiscreteState& d, const double* x) {
  RefreshBasis(d, x);
  if (projector_generation_ == basis_generation_) return projector_;
  const int n = model_.num_states();
  const auto b = basis_.leftCols(sliding_rank_);
  projector_.setIdentity(n, n);
  projector_.noalias() -= b * b.transpose();
  projector_generation_ = basis_generation_;
  return projector_;
}

const ActiveField::FilippovSides& ActiveField::Filippov(const DiscreteState& d, const double* x) {
  const int n = model_.num_states();
  const int k = d.filippov;
  side_state_ = d;
  side_state_.filippov = -1;
  sides_.minus.resize(n);
  sides_.plus.resize(n);
  sides_.normal.resize(n);
  side_state_.side[k] = -1;
  model_.FreeField(side_state_, x, sides_.minus.data());
  side_state_.side[k] = +1;
  model_.FreeField(side_state_, x, sides_.plus.data());
  model_.SurfaceGradient(k, d, x, sides_.normal.data());
  sides_.rate_minus = sides_.normal.dot(sides_.minus);
  sides_.rate_plus = sides_.normal.dot(sides_.plus);
  // The integrator slides only where rate_minus > 0 > rate_plus, so the denominator is positive.
  sides_.a = sides_.rate_minus / (sides_.rate_minus - sides_.rate_plus);
  return sides_;
}

// (1 - a) D- + a D+ + d grad a^T from the derivatives D-, D+ of both sides' fields (with respect
// to the state or to the parameters), with grad a = (q- grad q+ - q+ grad q-) / (q- - q+)^2 and
// grad q = D^T n (n constant).
void ActiveField::CombineSides(const Matrix& minus, const Matrix& plus, double* out) const {
  const FilippovSides& s = sides_;
  const double gap = s.rate_minus - s.rate_plus;
  const Vector grad_a =
      (s.rate_minus * (plus.transpose() * s.normal) - s.rate_plus * (minus.transpose() * s.normal)) /
      (gap * gap);
  Eigen::Map<Matrix> result(out, minus.rows(), minus.cols());
  result = (1 - s.a) * minus + s.a * plus;
  result.noalias() += s.Jump() * grad_a.transpose();
}

void ActiveField::SideDerivatives(const DiscreteState& d, const double* x, SideDerivative derivative,
                                  int cols, Matrix& minus, Matrix& plus) {
  Filippov(d, x);
  minus.resize(model_.num_states(), cols);
  plus.resize(model_.num_states(), cols);
  side_state_.side[d.filippov] = -1;
  (model_.*derivative)(side_state_, x, minus.data());
  side_state_.side[d.filippov] = +1;
  (model_.*derivative)(side_state_, x, plus.data());
}

void ActiveField::FilippovJacobian(const DiscreteState& d, const double* x, double* dfdx) {
  SideDerivatives(d, x, &HybridModel::FreeJacobian, model_.num_states(), jacobian_minus_,
                  jacobian_plus_);
  CombineSides(jacobian_minus_, jacobian_plus_, dfdx);
}

void ActiveField::FilippovParameterJacobian(const DiscreteState& d, const double* x,
                                            double* dfdp) {
  SideDerivatives(d, x, &HybridModel::FreeParameterJacobian, model_.num_parameters(), dp_minus_,
                  dp_plus_);
  CombineSides(dp_minus_, dp_plus_, dfdp);
}

Vector ActiveField::AdjointColumnOf(const Eigen::Ref<const Matrix>& filippov_jacobian) const {
  const Vector jump = sides_.Jump();
  const Vector field = (1 - sides_.a) * sides_.minus + sides_.a * sides_.plus;
  const Vector jump_rate = (jacobian_plus_ - jacobian_minus_) * field;
  return (jump_rate - filippov_jacobian * jump) / sides_.normal.dot(jump);
}

Vector ActiveField::FilippovAdjointColumn(const DiscreteState& d, const double* x) {
  const int n = model_.num_states();
  work_.resize(n, n);
  FilippovJacobian(d, x, work_.data());
  return AdjointColumnOf(work_);
}

void ActiveField::ProjectOntoWalls(const DiscreteState& d, const double* x, Eigen::Ref<Vector> v) {
  if (!d.AnySliding()) return;
  RefreshBasis(d, x);
  ProjectEntries(v.data(), 1);
}

void ActiveField::ProjectEntries(double* v, size_t stride) {
  const int k = static_cast<int>(basis_rows_.size()), m = sliding_rank_;
  auto entry = [&](int t) -> double& { return v[stride * basis_rows_[t]]; };
  // A network's Jacobian columns are mostly zero on the sliding joints' rows: nothing to remove.
  bool touched = false;
  for (int t = 0; t < k && !touched; ++t) touched = entry(t) != 0;
  if (!touched) return;
  along_.resize(m);
  for (int c = 0; c < m; ++c) {
    double sum = 0;
    for (int t = 0; t < k; ++t) sum += basis_block_(t, c) * entry(t);
    along_[c] = sum;
  }
  for (int t = 0; t < k; ++t) {
    double sum = 0;
    for (int c = 0; c < m; ++c) sum += basis_block_(t, c) * along_[c];
    entry(t) -= sum;
  }
}

void ActiveField::ProjectAdjoint(const DiscreteState& d, const double* x, Vector& z) {
  ProjectOntoWalls(d, x, z);
  if (d.SlidingOnSurface()) {
    const FilippovSides& s = Filippov(d, x);
    const Vector jump = s.Jump();
    z -= s.normal * (jump.dot(z) / s.normal.dot(jump));
  }
}

void ActiveField::Field(const DiscreteState& d, const double* x, double* f) {
  if (d.SlidingOnSurface()) {
    const FilippovSides& s = Filippov(d, x);
    Eigen::Map<Vector>(f, model_.num_states()) = (1 - s.a) * s.minus + s.a * s.plus;
    return;
  }
  model_.FreeField(d, x, f);
  ProjectOntoWalls(d, x, Eigen::Map<Vector>(f, model_.num_states()));
}

void ActiveField::Jacobian(const DiscreteState& d, const double* x, double* dfdx) {
  const int n = model_.num_states();
  if (d.SlidingOnSurface()) {
    FilippovJacobian(d, x, dfdx);
    return;
  }
  model_.FreeJacobian(d, x, dfdx);
  if (!d.AnySliding()) return;
  RefreshBasis(d, x);
  // P J = J - B (B^T J), column by column.
  for (int j = 0; j < n; ++j) ProjectEntries(dfdx + static_cast<size_t>(n) * j, 1);
}

const std::vector<std::vector<int>>* ActiveField::JacobianStructure(const DiscreteState& d,
                                                                   const double* x) {
  const std::vector<std::vector<int>>* free = model_.FreeJacobianStructure();
  if (free == nullptr || d.SlidingOnSurface()) return nullptr;
  if (!d.AnySliding()) return free;
  RefreshBasis(d, x);
  if (structure_generation_ != basis_generation_) {
    // P J = J - B (B^T J): a column with an entry in a row of B gets every row of B.
    sliding_structure_ = *free;
    for (std::vector<int>& rows : sliding_structure_) {
      const bool touched = std::any_of(rows.begin(), rows.end(), [&](int r) {
        return std::binary_search(basis_rows_.begin(), basis_rows_.end(), r);
      });
      if (!touched) continue;
      rows.insert(rows.end(), basis_rows_.begin(), basis_rows_.end());
      std::sort(rows.begin(), rows.end());
      rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    }
    structure_generation_ = basis_generation_;
  }
  return &sliding_structure_;
}

void ActiveField::AdjointJacobian(const DiscreteState& d, const double* x, double* dfdx) {
  const int n = model_.num_states();
  if (d.SlidingOnSurface()) {
    // A = DF_s + (d' - DF_s d) n^T / (n . d), d' = (DF+ - DF-) F_s: z' = -A^T z keeps z . d = 0
    // and equals P_d^T of the adjoint of DF_s (docs/method.md, Filippov sliding).
    FilippovJacobian(d, x, dfdx);
    Eigen::Map<Matrix> out(dfdx, n, n);
    out.noalias() += AdjointColumnOf(out) * sides_.normal.transpose();
    return;
  }
  Jacobian(d, x, dfdx);
  if (!d.AnySliding()) return;
  // (P J) P = P J - (P J B) B^T, row by row.
  for (int i = 0; i < n; ++i) ProjectEntries(dfdx + i, n);
}

}  // namespace nsprc
