#pragma once

// Include this header only in the translation unit that defines a model: it instantiates the
// model's templated equations with Eigen's forward-mode AutoDiffScalar.

#include <Eigen/Core>  // before the AutoDiff module, which does not include it itself
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/AutoDiff>
#include <vector>

#include "nsprc/model/hybrid_model.h"
#include "nsprc/model/jacobian_coloring.h"

namespace nsprc {

// Derivatives are propagated in chunks of at most this many directions, in stack storage (no heap
// allocation per evaluation); larger models simply take several chunks.
inline constexpr int kAutoDiffChunk = 32;
using AutoDiffDerivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kAutoDiffChunk, 1>;
using AutoDiff = Eigen::AutoDiffScalar<AutoDiffDerivatives>;

// Wraps user equations into a HybridModel. `Equations` provides
//   static ModelSpec Spec();
//   template <class T> void Field(const DiscreteState&, const T* x, const T* p, T* dxdt) const;
// and, if its spec declares switching surfaces or hard walls,
//   template <class T> T Surface(int k, const DiscreteState&, const T* x, const T* p) const;
//   template <class T> T Wall(int j, const DiscreteState&, const T* x, const T* p) const;
// and, if it declares reset guards (SurfaceKind::kReset), the reset map x+ = R_k(x-):
//   template <class T> void Reset(int k, const DiscreteState&, const T* x, const T* p, T* x_after) const;
// written once for any scalar T (use `using std::exp;` etc. so that AutoDiff overloads are found).
// Equations that evaluate all surfaces, or single entries of the field, cheaper than one by one
// or all at once may provide (values as Surface and Field give them)
//   void Surfaces(const DiscreteState&, const double* x, const double* p, double* g) const;
//   double FieldRow(int i, const DiscreteState&, const double* x, const double* p) const;
// Equations that index x, p, surfaces, walls or choices by enums declare how many each enum has,
//   static constexpr int kNumStates, kNumParameters, kNumSurfaces, kNumWalls, kNumChoices;
// (any of them), and the constructor checks each against the spec: an enum that no longer
// matches its list would read the wrong state or parameter without any error.
template <class Equations>
class AutoDiffModel final : public HybridModel {
 public:
  explicit AutoDiffModel(Equations equations = {})
      : HybridModel(Equations::Spec()), equations_(std::move(equations)) {
    CheckCounts();
  }
  // Equations whose spec is known only at run time (a model file's).
  AutoDiffModel(ModelSpec spec, Equations equations)
      : HybridModel(std::move(spec)), equations_(std::move(equations)) {}

  // Equations may compute the initial state from the parameters:
  //   void InitialState(const double* p, double* x0) const;
  Vector InitialState() const override {
    if constexpr (requires(Vector& x) { equations_.InitialState(parameters().data(), x.data()); }) {
      Vector x(num_states());
      equations_.InitialState(parameters().data(), x.data());
      return x;
    } else {
      return HybridModel::InitialState();
    }
  }

  // Equations of a network may show it: const NetworkView* Network() const;
  const NetworkView* network() const override {
    if constexpr (requires { equations_.Network(); }) {
      return equations_.Network();
    } else {
      return nullptr;
    }
  }

  void FreeField(const DiscreteState& d, const double* x, double* f) const override {
    equations_.Field(d, x, parameters().data(), f);
  }

  void FreeJacobian(const DiscreteState& d, const double* x, double* dfdx) const override {
    const int n = num_states();
    auto field = [&](const auto* xa, const auto* pa, auto* out) { equations_.Field(d, xa, pa, out); };
    if constexpr (kFixedDirections > 0) {
      if (n == kFixedDirections) {
        DifferentiateFixed(field, x, dfdx);
        return;
      }
    }
    if (const JacobianColoring* coloring = CompressingColoring()) {
      if (coloring->colors <= 4) {
        DifferentiateColoredFixed<4>(*coloring, field, x, dfdx);
      } else if (coloring->colors <= 8) {
        DifferentiateColoredFixed<8>(*coloring, field, x, dfdx);
      } else {
        DifferentiateColored(*coloring, field, x, dfdx);
      }
      return;
    }
    Differentiate(n, n, field, x, /*wrt_state=*/true, dfdx);
  }

  // The colouring's structure where FreeJacobian compresses by it (it writes those entries only).
  const std::vector<std::vector<int>>* FreeJacobianStructure() const override {
    const JacobianColoring* coloring = CompressingColoring();
    return coloring ? &coloring->column_rows : nullptr;
  }

  void FreeParameterJacobian(const DiscreteState& d, const double* x, double* dfdp) const override {
    Differentiate(num_states(), num_parameters(),
                  [&](const AutoDiff* xa, const AutoDiff* pa, AutoDiff* out) {
                    equations_.Field(d, xa, pa, out);
                  }, x, /*wrt_state=*/false, dfdp);
  }

  double Surface(int k, const DiscreteState& d, const double* x) const override {
    return SurfaceOf(k, d, x, parameters().data());
  }
  void Surfaces(const DiscreteState& d, const double* x, double* g) const override {
    if constexpr (requires { equations_.Surfaces(d, x, x, g); }) {
      equations_.Surfaces(d, x, parameters().data(), g);
    } else {
      HybridModel::Surfaces(d, x, g);
    }
  }
  void FreeFieldRows(const DiscreteState& d, const double* x, const std::vector<int>& rows,
                     double* values) const override {
    if constexpr (requires { equations_.FieldRow(0, d, x, x); }) {
      for (size_t i = 0; i < rows.size(); ++i) {
        values[i] = equations_.FieldRow(rows[i], d, x, parameters().data());
      }
    } else {
      HybridModel::FreeFieldRows(d, x, rows, values);
    }
  }
  void SurfaceGradient(int k, const DiscreteState& d, const double* x, double* grad) const override {
    Differentiate(1, num_states(), [&](const AutoDiff* xa, const AutoDiff* pa, AutoDiff* out) {
      out[0] = SurfaceOf(k, d, xa, pa);
    }, x, /*wrt_state=*/true, grad);
  }
  double Wall(int j, const DiscreteState& d, const double* x) const override {
    return WallOf(j, d, x, parameters().data());
  }
  void WallGradient(int j, const DiscreteState& d, const double* x, double* grad) const override {
    Differentiate(1, num_states(), [&](const AutoDiff* xa, const AutoDiff* pa, AutoDiff* out) {
      out[0] = WallOf(j, d, xa, pa);
    }, x, /*wrt_state=*/true, grad);
  }

  void SurfaceParameterGradient(int k, const DiscreteState& d, const double* x,
                                double* grad) const override {
    Differentiate(1, num_parameters(), [&](const AutoDiff* xa, const AutoDiff* pa, AutoDiff* out) {
      out[0] = SurfaceOf(k, d, xa, pa);
    }, x, /*wrt_state=*/false, grad);
  }
  void WallParameterGradient(int j, const DiscreteState& d, const double* x,
                             double* grad) const override {
    Differentiate(1, num_parameters(), [&](const AutoDiff* xa, const AutoDiff* pa, AutoDiff* out) {
      out[0] = WallOf(j, d, xa, pa);
    }, x, /*wrt_state=*/false, grad);
  }

  void Reset(int k, const DiscreteState& d, const double* x, double* x_after) const override {
    if constexpr (kHasReset) {
      equations_.Reset(k, d, x, parameters().data(), x_after);
    } else {
      HybridModel::Reset(k, d, x, x_after);
    }
  }
  void ResetJacobian(int k, const DiscreteState& d, const double* x, double* dRdx) const override {
    DifferentiateReset(k, d, x, /*wrt_state=*/true, dRdx);
  }
  void ResetParameterJacobian(int k, const DiscreteState& d, const double* x,
                              double* dRdp) const override {
    DifferentiateReset(k, d, x, /*wrt_state=*/false, dRdp);
  }

  std::unique_ptr<HybridModel> Clone() const override {
    return std::make_unique<AutoDiffModel>(*this);
  }

  const Equations& equations() const { return equations_; }

 private:
  // The colouring FreeJacobian compresses by (fewer colours than states, and no fixed-size path
  // for all of them), or null.
  const JacobianColoring* CompressingColoring() const {
    if constexpr (kFixedDirections > 0) {
      if (num_states() == kFixedDirections) return nullptr;
    }
    if constexpr (requires { equations_.FieldColoring(); }) {
      const JacobianColoring* coloring = equations_.FieldColoring();
      if (coloring != nullptr && coloring->colors < num_states()) return coloring;
    }
    return nullptr;
  }

  static constexpr bool kHasReset = requires(const Equations& e, const DiscreteState& d,
                                             const double* x, double* out) {
    e.Reset(0, d, x, x, out);
  };

  void DifferentiateReset(int k, const DiscreteState& d, const double* x, bool wrt_state,
                          double* out) const {
    if constexpr (kHasReset) {
      Differentiate(num_states(), wrt_state ? num_states() : num_parameters(),
                    [&](const AutoDiff* xa, const AutoDiff* pa, AutoDiff* xr) {
                      equations_.Reset(k, d, xa, pa, xr);
                    }, x, wrt_state, out);
    } else if (wrt_state) {
      HybridModel::ResetJacobian(k, d, x, out);
    } else {
      HybridModel::ResetParameterJacobian(k, d, x, out);
    }
  }

  // `function` (rows outputs) at x and the parameters, with derivatives in `width` directions:
  // state i seeded in direction state_direction(i), parameter i in param_direction(i) (none
  // outside [0, width)). Returns the outputs.
  template <class Function, class StateDirection, class ParamDirection>
  const std::vector<AutoDiff>& RunSeeded(int rows, int width, const Function& function,
                                         const double* x, const StateDirection& state_direction,
                                         const ParamDirection& param_direction) const {
    thread_local std::vector<AutoDiff> xa, pa, fa;
    auto seed = [width](std::vector<AutoDiff>& v, const double* values, int size,
                        const auto& direction) {
      v.resize(size);
      for (int i = 0; i < size; ++i) {
        v[i].value() = values[i];
        v[i].derivatives().setZero(width);
        const int k = direction(i);
        if (k >= 0 && k < width) v[i].derivatives()[k] = 1.0;
      }
    };
    seed(xa, x, num_states(), state_direction);
    seed(pa, parameters().data(), num_parameters(), param_direction);
    fa.resize(rows);
    for (auto& f : fa) f = AutoDiff(0.0, AutoDiffDerivatives::Zero(width));
    function(xa.data(), pa.data(), fa.data());
    return fa;
  }

  // Column-major rows x cols derivative of `function` (rows outputs) with respect to the state
  // (cols = n) or the parameters (cols = m), seeded kAutoDiffChunk directions at a time.
  template <class Function>
  void Differentiate(int rows, int cols, const Function& function, const double* x, bool wrt_state,
                     double* out) const {
    for (int first = 0; first < cols; first += kAutoDiffChunk) {
      const int width = std::min(kAutoDiffChunk, cols - first);
      const auto active = [first](int i) { return i - first; };
      const auto none = [](int) { return -1; };
      const std::vector<AutoDiff>& fa =
          wrt_state ? RunSeeded(rows, width, function, x, active, none)
                    : RunSeeded(rows, width, function, x, none, active);
      for (int r = 0; r < rows; ++r) {
        const auto& der = fa[r].derivatives();
        for (int c = 0; c < width; ++c) {
          // A result that does not depend on any input has empty derivatives.
          out[r + static_cast<size_t>(rows) * (first + c)] = der.size() == 0 ? 0.0 : der[c];
        }
      }
    }
  }

  // Compiled equations with at most 8 states (sns-hip has 7) differentiate their field with
  // derivative vectors of fixed size: no size checks, unrolled, about twice as fast; their
  // Jacobian is evaluated at every node of the monodromy's Magnus sweep and along the adjoint.
  static constexpr int FixedDirections() {
    if constexpr (requires { Equations::kNumStates; }) {
      return Equations::kNumStates <= 8 ? Equations::kNumStates : 0;
    } else {
      return 0;
    }
  }
  static constexpr int kFixedDirections = FixedDirections();

  template <class Function>
  void DifferentiateFixed(const Function& function, const double* x, double* out) const {
    constexpr int n = kFixedDirections > 0 ? kFixedDirections : 1;
    using Fixed = Eigen::AutoDiffScalar<Eigen::Matrix<double, n, 1>>;
    const int m = num_parameters();
    thread_local std::vector<Fixed> pa;
    pa.resize(m);
    Fixed xa[n], fa[n];
    for (int i = 0; i < n; ++i) xa[i] = Fixed(x[i], n, i);  // the i-th unit direction
    const double* p = parameters().data();
    for (int i = 0; i < m; ++i) pa[i] = Fixed(p[i]);
    for (int i = 0; i < n; ++i) fa[i] = Fixed(0.0);
    function(xa, pa.data(), fa);
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) out[r + n * c] = fa[r].derivatives()[c];
    }
  }

  // The n x n state Jacobian of `function` (n outputs) from one derivative direction per colour
  // of `coloring` (kAutoDiffChunk colours at a time), each column read off its colour's
  // direction at its structurally nonzero rows.
  template <class Function>
  void DifferentiateColored(const JacobianColoring& coloring, const Function& function,
                            const double* x, double* out) const {
    const int n = num_states();
    std::fill(out, out + static_cast<size_t>(n) * n, 0.0);
    for (int first = 0; first < coloring.colors; first += kAutoDiffChunk) {
      const int width = std::min(kAutoDiffChunk, coloring.colors - first);
      const std::vector<AutoDiff>& fa = RunSeeded(
          n, width, function, x, [&](int i) { return coloring.color[i] - first; },
          [](int) { return -1; });
      for (int j = 0; j < n; ++j) {
        const int c = coloring.color[j] - first;
        if (c < 0 || c >= width) continue;
        for (int r : coloring.column_rows[j]) {
          const auto& der = fa[r].derivatives();
          out[r + static_cast<size_t>(n) * j] = der.size() == 0 ? 0.0 : der[c];
        }
      }
    }
  }

  // The same with fixed-size derivative vectors of `width` >= the colours: a network of joints
  // has a few colours whatever its size (4 for sns-chain), and fixed sizes are unrolled, with
  // no size to carry or reconcile (twice as fast as the dynamic vectors at 4 directions).
  template <int width, class Function>
  void DifferentiateColoredFixed(const JacobianColoring& coloring, const Function& function,
                                 const double* x, double* out) const {
    using Fixed = Eigen::AutoDiffScalar<Eigen::Matrix<double, width, 1>>;
    const int n = num_states(), m = num_parameters();
    thread_local std::vector<Fixed> xa, pa, fa;
    xa.resize(n);
    pa.resize(m);
    fa.resize(n);
    for (int i = 0; i < n; ++i) {
      xa[i] = Fixed(x[i]);  // zero derivatives
      xa[i].derivatives()[coloring.color[i]] = 1.0;
    }
    const double* p = parameters().data();
    for (int i = 0; i < m; ++i) pa[i] = Fixed(p[i]);
    for (Fixed& f : fa) f = Fixed(0.0);
    function(xa.data(), pa.data(), fa.data());
    std::fill(out, out + static_cast<size_t>(n) * n, 0.0);
    for (int j = 0; j < n; ++j) {
      for (int r : coloring.column_rows[j]) {
        out[r + static_cast<size_t>(n) * j] = fa[r].derivatives()[coloring.color[j]];
      }
    }
  }

  // std::logic_error naming the list whose size differs from the count the equations declare.
  void CheckCounts() const {
    const ModelSpec& s = spec();
    if (s.HasResets() && !kHasReset) {
      throw std::logic_error("model '" + s.name + "' declares reset guards but no Reset map");
    }
    auto check = [&](const char* what, int declared, size_t listed) {
      if (declared == static_cast<int>(listed)) return;
      throw std::logic_error("model '" + s.name + "': its equations index " +
                             std::to_string(declared) + " " + what + " but its spec lists " +
                             std::to_string(listed));
    };
    if constexpr (requires { Equations::kNumStates; }) {
      check("states", Equations::kNumStates, s.states.size());
    }
    if constexpr (requires { Equations::kNumParameters; }) {
      check("parameters", Equations::kNumParameters, s.parameters.size());
    }
    if constexpr (requires { Equations::kNumSurfaces; }) {
      check("switching surfaces", Equations::kNumSurfaces, s.surfaces.size());
    }
    if constexpr (requires { Equations::kNumWalls; }) {
      check("hard walls", Equations::kNumWalls, s.walls.size());
    }
    if constexpr (requires { Equations::kNumChoices; }) {
      check("choices", Equations::kNumChoices, s.choices.size());
    }
  }

  // Models without surfaces or walls need not write those functions (never called then).
  template <class T>
  T SurfaceOf(int k, const DiscreteState& d, const T* x, const T* p) const {
    if constexpr (requires { equations_.Surface(k, d, x, p); }) {
      return equations_.Surface(k, d, x, p);
    } else {
      return T(1.0);
    }
  }
  template <class T>
  T WallOf(int j, const DiscreteState& d, const T* x, const T* p) const {
    if constexpr (requires { equations_.Wall(j, d, x, p); }) {
      return equations_.Wall(j, d, x, p);
    } else {
      return T(1.0);
    }
  }

  Equations equations_;
};

}  // namespace nsprc
