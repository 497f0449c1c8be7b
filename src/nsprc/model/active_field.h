#pragma once

#include <cstdint>
#include <vector>

#include "nsprc/model/hybrid_model.h"

namespace nsprc {

// The vector field the state actually follows in a discrete state: the free field, with the normal
// component of every wall the state slides along projected out (F_slide = P F_free,
// P = I - sum n n^T over an orthonormal basis of the active wall normals). Walls are affine, so P
// is constant while sliding and the Jacobian of the sliding field is exactly P DF_free; their
// unit normals and the basis of each set of sliding walls are computed once (per parameter
// values) and cached. Holds workspace: one evaluator per thread.
//
// Sliding along a switching surface (DiscreteState::filippov, an affine g with normal n) follows
// the natural extension of the Filippov field, F_s = (1 - a) F- + a F+ with
// a = n.F- / (n.F- - n.F+), so n.F_s = 0 everywhere; its Jacobian is exact, a's gradient
// included. The adjoint there keeps z . d = 0 (d = F+ - F-, docs/method.md).
class ActiveField {
 public:
  explicit ActiveField(const HybridModel& model);

  const HybridModel& model() const { return model_; }

  void Field(const DiscreteState& d, const double* x, double* f);
  void Jacobian(const DiscreteState& d, const double* x, double* dfdx);  // n x n column-major
  // Per column, the rows where Jacobian(d, ...) can be anything but 0 (the free Jacobian's
  // structure, with the sliding walls' rows mixed), or null if not known (the model's structure
  // is not, or the state slides along a switching surface).
  const std::vector<std::vector<int>>* JacobianStructure(const DiscreteState& d, const double* x);
  // Jacobian for the adjoint while sliding, P DF_free P, which keeps the normal part of z zero.
  void AdjointJacobian(const DiscreteState& d, const double* x, double* dfdx);

  // n . F_free for wall j with its unit inward normal n: negative pushes into the wall.
  double WallPush(int j, const DiscreteState& d, const double* x);
  // The push of every wall the state slides along into push[j] (the others are left alone).
  // Each reads the free field's entries where its normal is nonzero only (FreeFieldRows).
  void SlidingWallPushes(const DiscreteState& d, const double* x, double* push);
  // Unit inward normal of wall j at x.
  const Vector& WallNormal(int j, const DiscreteState& d, const double* x);
  // Projector P onto the tangent space of every sliding wall (identity if none).
  const Matrix& Projector(const DiscreteState& d, const double* x);
  // v <- P v, as a low-rank update on the rows the walls' normals touch (P is symmetric: the
  // adjoint's projection too).
  void ProjectOntoWalls(const DiscreteState& d, const double* x, Eigen::Ref<Vector> v);
  // z -> the adjoint's projection in `d` where the sliding ends: P z for walls,
  // P_d^T z = z - n (d . z) / (n . d) for a switching surface; z unchanged if not sliding.
  void ProjectAdjoint(const DiscreteState& d, const double* x, Vector& z);

  // While sliding along a switching surface: both sides' free fields, the normal, n.F-, n.F+
  // and a, at x (Filippov() evaluates them; the accessors read the last evaluation).
  struct FilippovSides {
    Vector minus, plus, normal;
    double rate_minus = 0.0, rate_plus = 0.0, a = 0.0;
    Vector Jump() const { return plus - minus; }  // d
  };
  const FilippovSides& Filippov(const DiscreteState& d, const double* x);
  // n x m: the Filippov field's parameter derivative (1 - a) dF-/dp + a dF+/dp + d da/dp.
  void FilippovParameterJacobian(const DiscreteState& d, const double* x, double* dfdp);
  // While sliding along a surface: c = (d' - DF_s d) / (n . d), d' = (DF+ - DF-) F_s, so that
  // the adjoint's Jacobian is DF_s + c n^T (a variation off the surface, n . u != 0, is forced by
  // -(n . u) c relative to it).
  Vector FilippovAdjointColumn(const DiscreteState& d, const double* x);

 private:
  void RefreshCache(const DiscreteState& d, const double* x);
  // An orthonormal basis B of the sliding walls' normals (P = I - B B^T), as its first
  // `sliding_rank_` columns of basis_: applied as a low-rank update, O(n) per vector and
  // O(n^2) per matrix where P itself would cost O(n^2) and O(n^3); only B's nonzero rows
  // (`basis_rows_`: a network's wall normals touch one joint) take part.
  void RefreshBasis(const DiscreteState& d, const double* x);
  // v <- P v on the entries v[stride * r] (r a state), after RefreshBasis: by hand over B's rows,
  // with no temporaries (it runs in every field and Jacobian while a wall slides).
  void ProjectEntries(double* v, size_t stride);

  // The Filippov field's Jacobian into dfdx, both sides' Jacobians into jacobian_minus_/plus_.
  void FilippovJacobian(const DiscreteState& d, const double* x, double* dfdx);
  // Both sides' derivatives (FreeJacobian or FreeParameterJacobian, `cols` columns) at x.
  using SideDerivative = void (HybridModel::*)(const DiscreteState&, const double*, double*) const;
  void SideDerivatives(const DiscreteState& d, const double* x, SideDerivative derivative, int cols,
                       Matrix& minus, Matrix& plus);
  void CombineSides(const Matrix& minus, const Matrix& plus, double* out) const;
  // c of FilippovAdjointColumn from the last FilippovJacobian.
  Vector AdjointColumnOf(const Eigen::Ref<const Matrix>& filippov_jacobian) const;

  const HybridModel& model_;
  FilippovSides sides_;
  DiscreteState side_state_;
  Matrix jacobian_minus_, jacobian_plus_, dp_minus_, dp_plus_;
  Vector free_, normal_;
  Matrix jacobian_, basis_, projector_;
  // Cache: unit normals (one column per wall), valid for `cached_version_` of the parameters;
  // the basis for the sliding set `basis_walls_`, and the projector and sliding structure for
  // the basis they were made from (its generation).
  Matrix normals_;
  std::vector<std::vector<int>> normal_rows_;  // per wall: where its normal is nonzero
  std::vector<double> free_rows_;              // the free field there
  std::uint64_t cached_version_ = 0;
  std::vector<uint8_t> basis_walls_;
  bool basis_valid_ = false;
  std::uint64_t basis_generation_ = 0;
  std::uint64_t projector_generation_ = ~std::uint64_t{0};
  int sliding_rank_ = 0;
  std::vector<int> basis_rows_;  // the states where a column of the basis is nonzero
  std::vector<std::vector<int>> sliding_structure_;  // JacobianStructure for the basis
  std::uint64_t structure_generation_ = ~std::uint64_t{0};
  Matrix basis_block_;           // the basis at those rows
  Vector along_;                 // B^T v, for ProjectEntries
  Matrix work_;
};

}  // namespace nsprc
