#include "models/square_walls/square_walls.h"

#include "nsprc/model/autodiff_model.h"

namespace nsprc {
namespace {

enum State { kX, kY, kNumStates };
enum Parameter { kA, kW, kNumParameters };
enum Wall { kRight, kTop, kLeft, kBottom, kNumWalls };

struct Equations {
  // Checked against Spec() when the model is built.
  static constexpr int kNumStates = nsprc::kNumStates;
  static constexpr int kNumParameters = nsprc::kNumParameters;
  static constexpr int kNumWalls = nsprc::kNumWalls;

  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "square-walls";
    s.title = "Expanding rotation in the square [-1, 1]^2 with four hard walls";
    s.time_unit = "1";
    s.states = {{"x", "1", "horizontal position"}, {"y", "1", "vertical position"}};
    s.parameters = {{"a", 0.2, "1", "expansion rate", ParameterDomain::kPositive},
                    {"w", 1.0, "1", "angular velocity", ParameterDomain::kPositive}};
    s.walls = {{"x <= 1", "right wall"},
               {"y <= 1", "top wall"},
               {"x >= -1", "left wall"},
               {"y >= -1", "bottom wall"}};
    // Phase zero at liftoff from the right wall, at (1, a/w).
    s.phase_reference.liftoff_wall = kRight;
    s.initial_state = {1.0, 0.0};
    s.default_t_end = 30.0;
    return s;
  }

  template <class T>
  void Field(const DiscreteState&, const T* x, const T* p, T* dxdt) const {
    dxdt[kX] = p[kA] * x[kX] - p[kW] * x[kY];
    dxdt[kY] = p[kW] * x[kX] + p[kA] * x[kY];
  }
  template <class T>
  T Wall(int j, const DiscreteState&, const T* x, const T*) const {
    switch (j) {
      case kRight: return 1.0 - x[kX];
      case kTop: return 1.0 - x[kY];
      case kLeft: return 1.0 + x[kX];
      default: return 1.0 + x[kY];
    }
  }
};

}  // namespace

std::unique_ptr<HybridModel> MakeSquareWalls() {
  return std::make_unique<AutoDiffModel<Equations>>();
}

}  // namespace nsprc
