#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace nsprc {

// Static description of a hybrid model: what its states, parameters, surfaces and walls are.
// Pure data, written once per model; the numerics live in the model's templated equations.

struct StateInfo {
  std::string name;
  std::string unit;
  std::string description;
  double display_scale = 1.0;  // plots and tables show value * display_scale ...
  std::string display_unit;    // ... in this unit (empty: same as unit)
  // Absolute tolerance of the integrator for this state, in its unit (0: Accuracy::atol). For a
  // state that lives far below 1 (e.g. near 1e-8), so that its error is controlled relative to
  // its own size; distances between states (closure, transient) are measured with each state
  // scaled by max(Accuracy::atol, Accuracy::rtol) / atol.
  double atol = 0.0;
};

enum class ParameterDomain { kAny, kPositive, kNonNegative };

struct ParameterInfo {
  std::string name;
  double value = 0.0;  // default
  std::string unit;
  std::string description;
  ParameterDomain domain = ParameterDomain::kAny;
};

// A discrete model option fixed for a whole run, e.g. friction = theta|omega.
struct ChoiceInfo {
  std::string name;
  std::vector<std::string> values;
  int value = 0;  // default, index into values
  std::string description;
};

enum class SurfaceKind {
  kJump,    // the vector field jumps across g = 0: saltation matrix
  kKink,    // field continuous, Jacobian not: identity jump, but integration must stop there
  kMarker,  // the field ignores it: a section such as the phase reference
  kReset,   // a guard: crossed in its direction, the state jumps to R(x) (HybridModel::Reset)
};

// Switching surface g_k(x) = 0; the discrete state records the side (sign of g).
struct SurfaceInfo {
  std::string name;
  SurfaceKind kind = SurfaceKind::kJump;
  std::string description;
  // A guard (kReset) fires where g crosses zero this way (+1: rising); crossed the other way it
  // is a marker.
  int direction = 0;
  // A jump surface the state may slide along where both sides' fields point into it (Filippov);
  // g must then be affine in the state (a constant normal). Without it such a point is a status.
  bool filippov = false;

  bool IsResetGuard(int crossing_direction) const {
    return kind == SurfaceKind::kReset && crossing_direction == direction;
  }
};

// Hard wall c_j(x) >= 0. c must be affine in x (constant normal); the library derives landing,
// sliding with the projected field, and liftoff.
struct WallInfo {
  std::string name;
  std::string description;
};

// Phase zero: the trajectory crosses `surface` in `direction` (+1: g goes from negative to
// positive), or, if `liftoff_wall` >= 0, it lifts off that hard wall. At a reset's guard, phase
// zero is just after the reset.
struct PhaseReference {
  int surface = -1;
  int direction = +1;
  int liftoff_wall = -1;
  // Phase zero where sliding along `surface` ends, into the side `direction` (+1: g > 0).
  bool sliding_exit = false;
};

struct ModelSpec {
  std::string name;
  std::string source_file;  // the model file it was read from, as an absolute path (or empty)
  // What a model file's equations compute (model_file::DefinitionDigest), whatever its path or
  // comments; empty for a model compiled into nsprc.
  std::string definition_digest;
  std::string title;
  std::string time_unit;
  std::vector<StateInfo> states;
  std::vector<ParameterInfo> parameters;
  std::vector<ChoiceInfo> choices;
  std::vector<SurfaceInfo> surfaces;
  std::vector<WallInfo> walls;
  PhaseReference phase_reference;
  std::vector<double> initial_state;
  double default_t_end = 0.0;
  // Plot layout: each panel lists the states drawn together (empty: one panel per state).
  std::vector<std::vector<std::string>> plot_panels;

  int StateIndex(std::string_view name) const;      // -1 if absent
  int ParameterIndex(std::string_view name) const;  // -1 if absent
  int ChoiceIndex(std::string_view name) const;     // -1 if absent
  bool HasResets() const;
  // Checks internal consistency (sizes, indices, unique names); throws std::logic_error.
  void Validate() const;
};

const char* ToString(SurfaceKind kind);

}  // namespace nsprc
