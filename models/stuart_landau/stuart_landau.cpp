#include "models/stuart_landau/stuart_landau.h"

#include "nsprc/model/autodiff_model.h"

namespace nsprc {
namespace {

enum State { kX, kY, kNumStates };
enum Parameter { kW, kB, kNumParameters };

struct Equations {
  // Checked against Spec() when the model is built.
  static constexpr int kNumStates = nsprc::kNumStates;
  static constexpr int kNumParameters = nsprc::kNumParameters;

  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "stuart-landau";
    s.title = "Stuart-Landau oscillator (normal form of a supercritical Hopf bifurcation)";
    s.time_unit = "1";
    s.states = {{"x", "1", "real part of z"}, {"y", "1", "imaginary part of z"}};
    s.parameters = {{"w", 2.0, "1", "angular frequency at the origin"},
                    {"b", 1.0, "1", "shear: amplitude dependence of the frequency"}};
    // Phase zero on the positive x axis, crossed counter-clockwise (w > b).
    s.surfaces = {{"y = 0", SurfaceKind::kMarker, "phase reference"}};
    s.phase_reference = {0, +1};
    s.initial_state = {0.5, 0.0};
    s.default_t_end = 50.0;
    return s;
  }

  template <class T>
  void Field(const DiscreteState&, const T* x, const T* p, T* dxdt) const {
    const T r2 = x[kX] * x[kX] + x[kY] * x[kY];
    dxdt[kX] = x[kX] - p[kW] * x[kY] - r2 * (x[kX] - p[kB] * x[kY]);
    dxdt[kY] = p[kW] * x[kX] + x[kY] - r2 * (p[kB] * x[kX] + x[kY]);
  }
  template <class T>
  T Surface(int, const DiscreteState&, const T* x, const T*) const {
    return x[kY];
  }
};

}  // namespace

std::unique_ptr<HybridModel> MakeStuartLandau() {
  return std::make_unique<AutoDiffModel<Equations>>();
}

}  // namespace nsprc
