#include "nsprc/sim/linear_flow.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "nsprc/model/format.h"
#include "nsprc/sim/internal/cvode_solver.h"

namespace nsprc {

class LinearFlow::System final : public OdeSystem {
 public:
  System(int n, int columns, Coefficient coefficient)
      : n_(n), columns_(columns), coefficient_(std::move(coefficient)), x_(n), a_(n, n) {}

  void Bind(const Trajectory& trajectory, int segment) {
    trajectory_ = &trajectory;
    segment_ = &trajectory.segments[segment];
    evaluated_ = false;
  }

  int Rhs(double t, const double* y, double* f) override {
    Evaluate(t);
    Eigen::Map<const Matrix> in(y, n_, columns_);
    Eigen::Map<Matrix> out(f, n_, columns_);
    out.noalias() = a_ * in;
    return out.allFinite() ? 0 : 1;
  }
  int Jacobian(double t, const double*, double* jac) override {
    Evaluate(t);
    const int size = n_ * columns_;
    Eigen::Map<Matrix> out(jac, size, size);
    out.setZero();
    for (int c = 0; c < columns_; ++c) out.block(c * n_, c * n_, n_, n_) = a_;  // block diagonal
    return a_.allFinite() ? 0 : 1;
  }
  int Roots(double, const double*, double*) override { return 0; }

 private:
  // A(t) at gamma(t), from the dense output pieces of the bound segment. CVODES evaluates the
  // right-hand side at one t for every Newton iteration of a step: A is computed once per t.
  void Evaluate(double t) {
    if (evaluated_ && t == t_) return;
    evaluated_ = true;
    t_ = t;
    const DenseOutput& dense = trajectory_->dense;
    const int piece = dense.FindPiece(t, segment_->first_piece, segment_->end_piece);
    dense.Evaluate(piece, t, x_.data());
    coefficient_(segment_->discrete, x_.data(), a_.data());
  }

  int n_, columns_;
  Coefficient coefficient_;
  const Trajectory* trajectory_ = nullptr;
  const Segment* segment_ = nullptr;
  Vector x_;
  Matrix a_;
  bool evaluated_ = false;
  double t_ = 0.0;  // where a_ was evaluated
};

LinearFlow::LinearFlow(int n, int columns, const Accuracy& accuracy, Coefficient coefficient,
                       const std::vector<double>& atol)
    : system_(std::make_unique<System>(n, columns, std::move(coefficient))),
      solver_(std::make_unique<CvodeSolver>(n * columns, 0, accuracy, *system_, atol)) {}

namespace {

// s_i = atol_i / atol for the model's states.
std::vector<double> Scales(const ModelSpec& spec, const Accuracy& accuracy) {
  std::vector<double> s = StateAbsoluteTolerances(spec, accuracy);
  for (double& v : s) v /= accuracy.atol.all;
  return s;
}

// A column-major rows x columns matrix of tolerances: entry(atol, s, i, j) in the rows of the
// states, atol in any extra rows.
template <class Entry>
std::vector<double> EntryTolerances(const ModelSpec& spec, const Accuracy& accuracy, int rows,
                                    int columns, Entry entry) {
  const std::vector<double> s = Scales(spec, accuracy);
  const int n = static_cast<int>(s.size());
  std::vector<double> atol(static_cast<size_t>(rows) * columns, accuracy.atol.all);
  for (int j = 0; j < columns; ++j) {
    for (int i = 0; i < std::min(rows, n); ++i) {
      atol[static_cast<size_t>(j) * rows + i] = entry(accuracy.atol.all, s, i, j);
    }
  }
  return atol;
}

}  // namespace

std::vector<double> VariationalTolerances(const ModelSpec& spec, const Accuracy& accuracy, int rows,
                                          int columns) {
  const int n = static_cast<int>(spec.states.size());
  return EntryTolerances(spec, accuracy, rows, columns,
                         [n](double atol, const std::vector<double>& s, int i, int j) {
                           return atol * s[i] / (j < n ? s[j] : 1.0);
                         });
}

std::vector<double> AdjointTolerances(const ModelSpec& spec, const Accuracy& accuracy, int rows,
                                      int columns, double period) {
  std::vector<double> atol = EntryTolerances(spec, accuracy, rows, columns,
                                             [](double atol, const std::vector<double>& s, int i,
                                                int) { return atol / s[i]; });
  const double scale = period > 0 ? std::min(1.0, period) : 1.0;
  for (double& a : atol) a *= scale;
  return atol;
}

LinearFlow::~LinearFlow() = default;

const char* ToString(LinearFlowStatus status) {
  switch (status) {
    case LinearFlowStatus::kOk:
      return "ok";
    case LinearFlowStatus::kNonFinite:
      return "non_finite";
    case LinearFlowStatus::kSolverFailure:
      return "solver_failure";
  }
  return "?";
}

LinearFlowStatus LinearFlow::Integrate(const Trajectory& trajectory, int segment, double t_from,
                                       double t_to, Matrix& y,
                                       const std::vector<double>& output_times,
                                       const Observer& observer, DenseOutput* record) {
  message_.clear();
  if (record && record->dimension() != y.size()) {
    throw std::invalid_argument("LinearFlow::Integrate: the record's dimension is not Y's size");
  }
  if (t_from == t_to) return LinearFlowStatus::kOk;
  system_->Bind(trajectory, segment);
  solver_->Restart(t_from, y.data());
  const double direction = t_to > t_from ? 1.0 : -1.0;
  size_t next_output = 0;
  Matrix interpolated(y.rows(), y.cols());
  double t = t_from;
  while (direction * (t_to - t) > 0) {
    const auto step = solver_->Step(t_to);
    if (step.outcome == CvodeSolver::Outcome::kFailure) {
      message_ = "at t = " + FormatNumber(step.t) + ": ";
      // The callbacks fail only where A or Y is not finite.
      if (CvodeSolver::IsCallbackFailure(step.flag)) {
        message_ += "the linearisation or its solution is not finite (" +
                    solver_->Describe(step.flag) + ")";
        return LinearFlowStatus::kNonFinite;
      }
      message_ += solver_->Describe(step.flag);
      return LinearFlowStatus::kSolverFailure;
    }
    if (record) RecordStep(t, step.t, *record);
    t = step.t;
    while (next_output < output_times.size() && direction * (t - output_times[next_output]) >= 0) {
      solver_->Derivative(output_times[next_output], 0, interpolated.data());
      if (observer) observer(output_times[next_output], interpolated);
      ++next_output;
    }
  }
  y = Eigen::Map<const Matrix>(solver_->state(), y.rows(), y.cols());
  return LinearFlowStatus::kOk;
}

void LinearFlow::RecordStep(double t_previous, double t, DenseOutput& record) {
  // Taylor coefficients about the piece's upper end, as DenseOutput stores them: for a backward
  // step that is where the step began, still within the interpolating polynomial's interval.
  const double upper = std::max(t_previous, t);
  const int size = record.dimension();
  const int q = solver_->LastOrder();
  taylor_.resize(static_cast<size_t>(q + 1) * size);
  double factorial = 1.0;
  for (int k = 0; k <= q; ++k) {
    if (k > 0) factorial *= k;
    double* c = taylor_.data() + static_cast<size_t>(k) * size;
    solver_->Derivative(upper, k, c);
    for (int i = 0; i < size; ++i) c[i] /= factorial;
  }
  record.Append(std::min(t_previous, t), upper, q, taylor_.data());
}

SimulationCounters LinearFlow::counters() const { return solver_->counters(); }

std::string DescribeSegment(const Trajectory& trajectory, int segment) {
  const Segment& s = trajectory.segments[segment];
  return "segment " + std::to_string(segment + 1) + " of " +
         std::to_string(trajectory.segments.size()) + " (t = " + FormatNumber(s.t_begin) + " to " +
         FormatNumber(s.t_end) + ")";
}

}  // namespace nsprc
