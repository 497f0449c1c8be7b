#include "nsprc/sim/internal/cvode_solver.h"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <utility>

#include "nsprc/sim/internal/sundials_kernels.h"

namespace nsprc {

struct CvodeSolver::Impl {
  int n;
  int num_roots;
  OdeSystem& system;
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  N_Vector dky = nullptr;  // output buffer for CVodeGetDky, allocated once
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  void* memory = nullptr;
  bool initialised = false;
  int ns = 0;                        // number of sensitivity vectors (0: none)
  N_Vector* sensitivities = nullptr;
  SimulationCounters finished;  // counters of runs before the last restart
  std::string last_error;

  Impl(int n_, int roots, OdeSystem& s) : n(n_), num_roots(roots), system(s) {}

  ~Impl() {
    if (memory) CVodeFree(&memory);
    if (sensitivities) N_VDestroyVectorArray(sensitivities, ns);
    if (linear_solver) SUNLinSolFree(linear_solver);
    if (matrix) SUNMatDestroy(matrix);
    if (y) N_VDestroy(y);
    if (dky) N_VDestroy(dky);
    if (context) SUNContext_Free(&context);
  }

  SimulationCounters Current() const {
    SimulationCounters c;
    if (!initialised) return c;
    long v = 0;
    CVodeGetNumSteps(memory, &v);
    c.steps = v;
    CVodeGetNumRhsEvals(memory, &v);
    c.rhs_evaluations = v;
    CVodeGetNumJacEvals(memory, &v);
    c.jacobian_evaluations = v;
    CVodeGetNumGEvals(memory, &v);
    c.root_evaluations = v;
    return c;
  }

  static int Rhs(realtype t, N_Vector y, N_Vector f, void* data) {
    return static_cast<Impl*>(data)->system.Rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(f));
  }
  static int Jac(realtype t, N_Vector y, N_Vector, SUNMatrix jac, void* data, N_Vector, N_Vector,
                 N_Vector) {
    return static_cast<Impl*>(data)->system.Jacobian(t, N_VGetArrayPointer(y), SM_DATA_D(jac));
  }
  static int Roots(realtype t, N_Vector y, realtype* g, void* data) {
    return static_cast<Impl*>(data)->system.Roots(t, N_VGetArrayPointer(y), g);
  }
  static int SensRhs(int ns, realtype t, N_Vector y, N_Vector, N_Vector* s, N_Vector* s_dot,
                     void* data, N_Vector, N_Vector) {
    thread_local std::vector<const double*> in;
    thread_local std::vector<double*> out;
    in.resize(ns);
    out.resize(ns);
    for (int i = 0; i < ns; ++i) {
      in[i] = N_VGetArrayPointer(s[i]);
      out[i] = N_VGetArrayPointer(s_dot[i]);
    }
    return static_cast<Impl*>(data)->system.SensitivityRhs(t, N_VGetArrayPointer(y), ns, in.data(),
                                                            out.data());
  }
  void Load(const double* s0) {
    for (int i = 0; i < ns; ++i) {
      double* v = N_VGetArrayPointer(sensitivities[i]);
      for (int k = 0; k < n; ++k) v[k] = s0[static_cast<size_t>(i) * n + k];
    }
  }
  static void Error(int, const char* module, const char* function, char* message, void* data) {
    static_cast<Impl*>(data)->last_error =
        std::string(module) + "/" + function + ": " + (message ? message : "");
  }
};

namespace {

void Check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODES setup failed in ") + what);
}

}  // namespace

CvodeSolver::CvodeSolver(int n, int num_roots, const Accuracy& accuracy, OdeSystem& system,
                         const std::vector<double>& atol)
    : impl_(std::make_unique<Impl>(n, num_roots, system)) {
  Impl& s = *impl_;
  Check(SUNContext_Create(nullptr, &s.context), "SUNContext_Create");
  s.y = N_VNew_Serial(n, s.context);
  if (!s.y) throw std::runtime_error("CVODES: cannot allocate the state vector");
  N_VConst(0.0, s.y);
  // Fused vector operations work on arrays of vectors in one call: CVODES uses them for the
  // Nordsieck history and the sensitivities, where per-call overhead dominates at small n.
  Check(N_VEnableFusedOps_Serial(s.y, SUNTRUE), "N_VEnableFusedOps_Serial");
  sundials_kernels::UseForVector(s.y);
  s.dky = N_VClone(s.y);
  s.memory = CVodeCreate(CV_BDF, s.context);
  if (!s.memory) throw std::runtime_error("CVODES: CVodeCreate failed");
  Check(CVodeSetErrHandlerFn(s.memory, &Impl::Error, &s), "CVodeSetErrHandlerFn");
  Check(CVodeInit(s.memory, &Impl::Rhs, 0.0, s.y), "CVodeInit");
  Check(CVodeSetUserData(s.memory, &s), "CVodeSetUserData");
  bool uniform = true;
  for (double a : atol) uniform &= a == accuracy.atol.all;
  if (uniform) {
    Check(CVodeSStolerances(s.memory, accuracy.rtol, accuracy.atol.all), "CVodeSStolerances");
  } else {
    if (static_cast<int>(atol.size()) != n) throw std::logic_error("CvodeSolver: atol size");
    N_Vector v = N_VClone(s.y);
    for (int i = 0; i < n; ++i) N_VGetArrayPointer(v)[i] = atol[i];
    const int flag = CVodeSVtolerances(s.memory, accuracy.rtol, v);  // CVODES keeps a copy
    N_VDestroy(v);
    Check(flag, "CVodeSVtolerances");
  }
  s.matrix = SUNDenseMatrix(n, n, s.context);
  s.linear_solver = sundials_kernels::NewDenseSolver(n, s.context);
  if (!s.matrix || !s.linear_solver) throw std::runtime_error("CVODES: cannot create linear solver");
  sundials_kernels::UseForMatrix(s.matrix);
  Check(CVodeSetLinearSolver(s.memory, s.linear_solver, s.matrix), "CVodeSetLinearSolver");
  Check(CVodeSetJacFn(s.memory, &Impl::Jac), "CVodeSetJacFn");
  if (num_roots > 0) {
    Check(CVodeRootInit(s.memory, num_roots, &Impl::Roots), "CVodeRootInit");
    Check(CVodeSetNoInactiveRootWarn(s.memory), "CVodeSetNoInactiveRootWarn");
  }
}

CvodeSolver::~CvodeSolver() = default;

void CvodeSolver::Restart(double t0, const double* x0) {
  Impl& s = *impl_;
  double* y = N_VGetArrayPointer(s.y);
  for (int i = 0; i < s.n; ++i) y[i] = x0[i];
  if (s.initialised) {
    s.finished += s.Current();
    s.finished.restarts += 1;
  }
  Check(CVodeReInit(s.memory, t0, s.y), "CVodeReInit");
  s.initialised = true;
}

void CvodeSolver::SetRootDirections(const std::vector<int>& directions) {
  if (impl_->num_roots == 0) return;
  std::vector<int> copy = directions;
  Check(CVodeSetRootDirection(impl_->memory, copy.data()), "CVodeSetRootDirection");
}

void CvodeSolver::SetMaxStep(double h_max) {
  Check(CVodeSetMaxStep(impl_->memory, h_max), "CVodeSetMaxStep");
}

void CvodeSolver::EnableSensitivities(int ns, const double* s0) {
  Impl& s = *impl_;
  s.ns = ns;
  s.sensitivities = N_VCloneVectorArray(ns, s.y);
  if (!s.sensitivities) throw std::runtime_error("CVODES: cannot allocate sensitivities");
  s.Load(s0);
  Check(CVodeSensInit(s.memory, ns, CV_SIMULTANEOUS, &Impl::SensRhs, s.sensitivities),
        "CVodeSensInit");
  Check(CVodeSensEEtolerances(s.memory), "CVodeSensEEtolerances");
  // Not in the error test: steered by the state's steps, the sensitivities still agree with the
  // monodromy of the Magnus and linear-flow sweeps to 1e-6 (tests/orbit), at half the cost.
  Check(CVodeSetSensErrCon(s.memory, SUNFALSE), "CVodeSetSensErrCon");
}

void CvodeSolver::RestartSensitivities(const double* s0) {
  Impl& s = *impl_;
  s.Load(s0);
  Check(CVodeSensReInit(s.memory, CV_SIMULTANEOUS, s.sensitivities), "CVodeSensReInit");
}

void CvodeSolver::Sensitivities(double t, double* out) const {
  const Impl& s = *impl_;
  Check(CVodeGetSensDky(s.memory, t, 0, s.sensitivities), "CVodeGetSensDky");
  for (int i = 0; i < s.ns; ++i) {
    const double* v = N_VGetArrayPointer(s.sensitivities[i]);
    for (int k = 0; k < s.n; ++k) out[static_cast<size_t>(i) * s.n + k] = v[k];
  }
}

CvodeSolver::StepResult CvodeSolver::Step(double t_stop) {
  Impl& s = *impl_;
  Check(CVodeSetStopTime(s.memory, t_stop), "CVodeSetStopTime");
  double t = 0.0;
  const int flag = CVode(s.memory, t_stop, s.y, &t, CV_ONE_STEP);
  if (flag == CV_ROOT_RETURN) return {Outcome::kRoot, t, flag};
  if (flag == CV_TSTOP_RETURN) return {Outcome::kStop, t, flag};
  if (flag >= 0) return {Outcome::kStep, t, flag};
  return {Outcome::kFailure, t, flag};
}

const double* CvodeSolver::state() const { return N_VGetArrayPointer(impl_->y); }

std::vector<int> CvodeSolver::RootsFound() const {
  std::vector<int> found(impl_->num_roots, 0);
  if (impl_->num_roots > 0) CVodeGetRootInfo(impl_->memory, found.data());
  return found;
}

void CvodeSolver::Derivative(double t, int k, double* out) const {
  Check(CVodeGetDky(impl_->memory, t, k, impl_->dky), "CVodeGetDky");
  const double* v = N_VGetArrayPointer(impl_->dky);
  for (int i = 0; i < impl_->n; ++i) out[i] = v[i];
}

int CvodeSolver::LastOrder() const {
  int q = 0;
  CVodeGetLastOrder(impl_->memory, &q);
  return q;
}

double CvodeSolver::CurrentTime() const {
  double t = 0.0;
  CVodeGetCurrentTime(impl_->memory, &t);
  return t;
}

SimulationCounters CvodeSolver::counters() const {
  SimulationCounters c = impl_->finished;
  c += impl_->Current();
  return c;
}

long CvodeSolver::steps() const {
  long current = 0;
  if (impl_->initialised) CVodeGetNumSteps(impl_->memory, &current);
  return impl_->finished.steps + current;
}

std::string CvodeSolver::Describe(int flag) const {
  char* name = CVodeGetReturnFlagName(flag);  // allocated by CVODES
  std::string text = name ? name : "unknown flag";
  free(name);
  if (!impl_->last_error.empty()) text += " (" + impl_->last_error + ")";
  return text;
}

bool CvodeSolver::IsStepSizeFailure(int flag) {
  return flag == CV_ERR_FAILURE || flag == CV_CONV_FAILURE || flag == CV_TOO_CLOSE ||
         flag == CV_LSETUP_FAIL || flag == CV_LSOLVE_FAIL;
}
bool CvodeSolver::IsCallbackFailure(int flag) {
  return flag == CV_RHSFUNC_FAIL || flag == CV_REPTD_RHSFUNC_ERR || flag == CV_UNREC_RHSFUNC_ERR ||
         flag == CV_FIRST_RHSFUNC_ERR || flag == CV_RTFUNC_FAIL;
}
bool CvodeSolver::IsTooMuchWork(int flag) { return flag == CV_TOO_MUCH_WORK; }

}  // namespace nsprc
