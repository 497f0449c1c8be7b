#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "nsprc/sim/accuracy.h"
#include "nsprc/sim/linear_flow_status.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {

class CvodeSolver;

// Integrates a linear ODE dY/dt = A(t) Y (Y an n x k matrix) along one segment of a stored
// trajectory, forward (variational equation) or backward (adjoint), with CVODES (BDF, exact
// Jacobian). A(t) comes from `coefficient` at the state gamma(t) of the trajectory's dense output
// and the segment's frozen discrete state.
class LinearFlow {
 public:
  // Writes the n x n column-major matrix A at state x in discrete state d.
  using Coefficient = std::function<void(const DiscreteState& d, const double* x, double* a)>;
  using Observer = std::function<void(double t, const Matrix& y)>;

  // `atol`: one absolute tolerance per entry of Y (n x columns, column-major; see
  // VariationalTolerances and AdjointTolerances), or empty for accuracy.atol everywhere.
  LinearFlow(int n, int columns, const Accuracy& accuracy, Coefficient coefficient,
             const std::vector<double>& atol = {});
  ~LinearFlow();
  LinearFlow(const LinearFlow&) = delete;
  LinearFlow& operator=(const LinearFlow&) = delete;

  // Integrates y (n x k) from t_from to t_to (either direction) along `segment` of `trajectory`.
  // `output_times` (strictly between, ordered in the direction of integration) are reported to
  // `observer` with interpolated values. Returns kOk, or why CVODES stopped (see message()).
  // `record`, if given (dimension n k, Y column-major), gets one piece per internal step: the
  // step's interpolating polynomial, as accurate as the output values. Pieces are appended in the
  // order of integration, so a backward record is descending in t until DenseOutput::Reverse().
  LinearFlowStatus Integrate(const Trajectory& trajectory, int segment, double t_from, double t_to,
                             Matrix& y, const std::vector<double>& output_times = {},
                             const Observer& observer = {}, DenseOutput* record = nullptr);

  const std::string& message() const { return message_; }
  SimulationCounters counters() const;

 private:
  class System;
  // Appends the step just taken, between t_previous and t, to `record`.
  void RecordStep(double t_previous, double t, DenseOutput& record);

  std::unique_ptr<System> system_;
  std::unique_ptr<CvodeSolver> solver_;
  std::string message_;
  std::vector<double> taylor_;  // RecordStep's coefficients
};

// Absolute tolerances for a linear flow along a cycle of `spec`, from each state's own
// (StateAbsoluteTolerances), for Y with `rows` >= n rows and `columns` columns; rows past the n
// states (quadratures, the augmented constant row) take accuracy.atol. With s_i = atol_i / atol
// the scale of state i:
//   forward (variational, dx_i / dx_j): atol s_i / s_j in column j < n, atol_i in columns >= n
//   (the response to a parameter, in state i's units);
//   adjoint (z_i, per unit of state i): atol / s_i in every column, times min(1, period): z and
//   the quadratures of dT/dp are in time units, so a cycle of 1e-6 time units has z of that size
//   (its dT/dI was good to 7e-6 only).
// Without per-state tolerances every entry is accuracy.atol.
std::vector<double> VariationalTolerances(const ModelSpec& spec, const Accuracy& accuracy, int rows,
                                          int columns);
std::vector<double> AdjointTolerances(const ModelSpec& spec, const Accuracy& accuracy, int rows,
                                      int columns, double period);

// "segment 3 of 12 (t = 10.5 to 20.25)": where a linear-flow sweep stopped, for its message.
std::string DescribeSegment(const Trajectory& trajectory, int segment);

}  // namespace nsprc
