#pragma once

#include <cstdint>

#include "nsprc/model/hybrid_model.h"

namespace nsprc {

// The vector field the state actually follows in a discrete state: the free field, with the normal
// component of every wall the state slides along projected out (F_slide = P F_free,
// P = I - sum n n^T over an orthonormal basis of the active wall normals). Walls are affine, so P
// is constant while sliding and the Jacobian of the sliding field is exactly P DF_free; their
// unit normals and the basis of each set of sliding walls are computed once (per parameter
// values) and cached. Holds workspace: one evaluator per thread.
class ActiveField {
 public:
  explicit ActiveField(const HybridModel& model);

  const HybridModel& model() const { return model_; }

  void Field(const DiscreteState& d, const double* x, double* f);
  void Jacobian(const DiscreteState& d, const double* x, double* dfdx);  // n x n column-major
  // Jacobian for the adjoint while sliding, P DF_free P, which keeps the normal part of z zero.
  void AdjointJacobian(const DiscreteState& d, const double* x, double* dfdx);

  // n . F_free for wall j with its unit inward normal n: negative pushes into the wall.
  double WallPush(int j, const DiscreteState& d, const double* x);
  // The push of every wall the state slides along into push[j] (the others are left alone):
  // one evaluation of the free field for all of them.
  void SlidingWallPushes(const DiscreteState& d, const double* x, double* push);
  // Unit inward normal of wall j at x.
  const Vector& WallNormal(int j, const DiscreteState& d, const double* x);
  // Projector P onto the tangent space of every sliding wall (identity if none).
  const Matrix& Projector(const DiscreteState& d, const double* x);

 private:
  void RefreshCache(const DiscreteState& d, const double* x);
  // An orthonormal basis B of the sliding walls' normals (P = I - B B^T), as its first
  // `sliding_rank_` columns of basis_: applied as a low-rank update, O(n) per vector and
  // O(n^2) per matrix where P itself would cost O(n^2) and O(n^3).
  void RefreshBasis(const DiscreteState& d, const double* x);

  const HybridModel& model_;
  Vector free_, normal_;
  Matrix jacobian_, basis_, projector_;
  // Cache: unit normals (one column per wall), valid for `cached_version_` of the parameters,
  // and the projector for the sliding set `projector_mask_`.
  Matrix normals_;
  std::uint64_t cached_version_ = 0;
  std::uint64_t basis_mask_ = ~std::uint64_t{0};
  std::uint64_t projector_mask_ = ~std::uint64_t{0};
  int sliding_rank_ = 0;
  Matrix work_;
};

}  // namespace nsprc
