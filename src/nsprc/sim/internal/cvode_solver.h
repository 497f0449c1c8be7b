#pragma once

// Internal: the one RAII wrapper around SUNDIALS CVODES. Nothing of SUNDIALS leaks past it.

#include <memory>
#include <string>
#include <vector>

#include "nsprc/sim/accuracy.h"
#include "nsprc/sim/counters.h"

namespace nsprc {

// What CVODES integrates. Callbacks return 0 on success, > 0 for a recoverable failure (CVODES
// retries with a smaller step) and < 0 for an unrecoverable one.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int Rhs(double t, const double* x, double* f) = 0;
  virtual int Jacobian(double t, const double* x, double* dfdx) = 0;  // column-major n x n
  virtual int Roots(double t, const double* x, double* g) = 0;
  // Forward sensitivities s_i' = DF s_i (i < ns), for systems that enable them.
  virtual int SensitivityRhs(double t, const double* x, int ns, const double* const* s,
                             double* const* s_dot) {
    (void)t, (void)x, (void)ns, (void)s, (void)s_dot;
    return -1;
  }
};

class CvodeSolver {
 public:
  enum class Outcome { kStep, kRoot, kStop, kFailure };
  struct StepResult {
    Outcome outcome;
    double t;
    int flag;  // the CVODES return flag
  };

  // BDF with a dense direct linear solver and the system's exact Jacobian. `atol`: one absolute
  // tolerance per variable (CVodeSVtolerances), or empty for accuracy.atol for every variable.
  CvodeSolver(int n, int num_roots, const Accuracy& accuracy, OdeSystem& system,
              const std::vector<double>& atol = {});
  ~CvodeSolver();
  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;

  // (Re)starts the integration at (t0, x0): the method's history is discarded.
  void Restart(double t0, const double* x0);
  void SetRootDirections(const std::vector<int>& directions);
  void SetMaxStep(double h_max);

  // Forward sensitivities (the variational equation) with the simultaneous corrector, which reuses
  // the Newton matrix of the state; they stay out of the error test. `s0` is n x ns, column-major.
  void EnableSensitivities(int ns, const double* s0);
  // After Restart(): restart the sensitivities from s0.
  void RestartSensitivities(const double* s0);
  // Sensitivities at t within the last step, n x ns column-major.
  void Sensitivities(double t, double* s) const;

  // One internal step towards t_stop (never past it). The state at the returned t is in state().
  StepResult Step(double t_stop);
  const double* state() const;
  std::vector<int> RootsFound() const;
  // k-th derivative of the interpolating polynomial of the last step, at t in [t_n - h_n, t_n].
  void Derivative(double t, int k, double* out) const;
  int LastOrder() const;
  double CurrentTime() const;

  // Counters since construction (accumulated across restarts); events are not the solver's.
  SimulationCounters counters() const;
  // Its steps alone, as cheap as a step's bookkeeping must be.
  long steps() const;
  // The flag's name and CVODES' last error message.
  std::string Describe(int flag) const;
  static bool IsStepSizeFailure(int flag);
  static bool IsCallbackFailure(int flag);
  static bool IsTooMuchWork(int flag);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace nsprc
