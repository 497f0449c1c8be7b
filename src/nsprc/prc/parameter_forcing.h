#pragma once

#include <vector>

#include "nsprc/model/active_field.h"
#include "nsprc/sim/trajectory.h"

namespace nsprc {

// What a static change of parameters p -> p + dp does to a variation u along a stored cycle, for a
// chosen list of parameters (one column each). Three effects:
//   the active field changes: du/dt = A u + P dF_free/dp dp (P projects out sliding walls);
//   a parameter that moves a switching surface or wall shifts the crossing or landing time,
//   which jumps u by an impulse: u+ = S u- + (F+ - F-) g_p / (n . F-) dp; a reset map R that
//   depends on p adds its own: u+ = S u- + (dR/dp + (F+ - DR F-) g_p / (n . F-)) dp;
//   while sliding, the wall itself is displaced: u keeps the normal offset w_p dp, with
//   w_p = -G (G^T G)^-1 c_p (G: gradients of the sliding walls), and the tangential motion feels it
//   through DF w_p; sliding along a moved switching surface, u keeps n . u = -g_p, which forces the
//   adjoint's Jacobian DF_s + c n^T by c g_p (ActiveField::FilippovAdjointColumn).
// Walls are affine in the state; a parameter may tilt them (their normals' change enters the
// sliding projector and the liftoff condition). Holds workspace: one per thread.
class ParameterForcing {
 public:
  ParameterForcing(const HybridModel& model, std::vector<int> parameters);

  int num_states() const { return n_; }
  int size() const { return static_cast<int>(parameters_.size()); }
  const std::vector<int>& parameters() const { return parameters_; }
  ActiveField& active() { return active_; }

  // n x size: P dF_free/dp, the forcing of the forward variation with the active Jacobian P DF.
  const Matrix& FieldDerivative(const DiscreteState& d, const double* x);
  // n x size: the forcing relative to the adjoint's Jacobian P DF P, which drops u's normal
  // offset: P (dF_free/dp + DF_free w_p). Equal to FieldDerivative off the walls.
  const Matrix& AdjointForcing(const DiscreteState& d, const double* x);
  // n x size: the impulse b at an event (zero at a liftoff, where the field is continuous).
  Matrix EventImpulse(const Event& event);
  // n x size: the normal offset w_p of the walls slid along in `d` (zero if none).
  Matrix WallOffset(const DiscreteState& d, const double* x);
  // 1 x size: how p moves the liftoff condition n . F_free = 0 of wall j: n . dF_free/dp, and
  // dn/dp . F_free for a parameter that tilts the wall.
  Matrix LiftoffShift(int wall, const DiscreteState& d, const double* x);
  // 1 x size: how p moves switching surface k: dg_k/dp.
  Matrix SurfaceShift(int surface, const DiscreteState& d, const double* x);
  // n x size: while sliding along a switching surface (Filippov), u's part along d = F+ - F-
  // that keeps it on the moved surface: -d (dg/dp) / (n . d) (zero if not sliding on one).
  Matrix SurfaceOffset(const DiscreteState& d, const double* x);
  // 1 x size: how p moves the exit condition n . F_side = 0 of a sliding exit into `side`.
  Matrix SlidingExitShift(int surface, int side, const DiscreteState& d, const double* x);

 private:
  // dF_free/dp restricted to the chosen parameters, into free_dp_.
  void FreeDerivative(const DiscreteState& d, const double* x);
  // out += (dP/dp) F_free while sliding: a parameter that tilts a wall turns the projector.
  void AddProjectorChange(const DiscreteState& d, const double* x, Matrix& out);
  const Matrix& NormalChange(int wall, const DiscreteState& d, const double* x);
  // The same for switching surface k's gradient (a Filippov surface is affine in x).
  const Matrix& SurfaceNormalChange(int surface, const DiscreteState& d, const double* x);
  using ParameterGradient = void (HybridModel::*)(int, const DiscreteState&, const double*,
                                                  double*) const;
  const Matrix& GradientChange(std::vector<Matrix>& cache, int count, int index,
                               ParameterGradient gradient, const DiscreteState& d,
                               const double* x);

  const HybridModel& model_;
  std::vector<int> parameters_;
  int n_, m_;
  ActiveField active_;
  Matrix full_dp_;     // n x m, every parameter
  Matrix free_dp_;     // n x size
  Matrix jacobian_;    // n x n
  Matrix result_;      // n x size
  Vector full_grad_;   // m
  std::vector<Matrix> normal_change_;  // per wall, n x size once computed (NormalChange)
  std::vector<Matrix> surface_normal_change_;  // per surface (SurfaceNormalChange)
};

}  // namespace nsprc
