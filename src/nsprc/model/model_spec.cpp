#include "nsprc/model/model_spec.h"

#include <cmath>
#include <set>
#include <stdexcept>

namespace nsprc {
namespace {

template <class Info>
int IndexByName(const std::vector<Info>& items, std::string_view name) {
  for (size_t i = 0; i < items.size(); ++i) {
    if (items[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

int ModelSpec::StateIndex(std::string_view n) const { return IndexByName(states, n); }
int ModelSpec::ParameterIndex(std::string_view n) const { return IndexByName(parameters, n); }
int ModelSpec::ChoiceIndex(std::string_view n) const { return IndexByName(choices, n); }

void ModelSpec::Validate() const {
  auto fail = [this](const std::string& what) {
    throw std::logic_error("model '" + name + "': " + what);
  };
  if (states.empty()) fail("no states");
  if (initial_state.size() != states.size()) fail("initial_state has the wrong size");
  for (const auto& s : states) {
    if (!(s.atol >= 0) || !std::isfinite(s.atol)) fail("state '" + s.name + "' has a bad atol");
  }
  std::set<std::string> names;
  for (const auto& s : states) names.insert(s.name);
  for (const auto& p : parameters) names.insert(p.name);
  for (const auto& c : choices) names.insert(c.name);
  if (names.size() != states.size() + parameters.size() + choices.size()) {
    fail("state, parameter and choice names must be unique");
  }
  for (const auto& c : choices) {
    if (c.value < 0 || c.value >= static_cast<int>(c.values.size())) fail("choice default out of range");
  }
  const int n_surfaces = static_cast<int>(surfaces.size());
  const int n_walls = static_cast<int>(walls.size());
  if (phase_reference.liftoff_wall >= 0) {
    if (phase_reference.liftoff_wall >= n_walls) fail("phase_reference names an unknown wall");
  } else if (phase_reference.surface < 0 || phase_reference.surface >= n_surfaces) {
    fail("phase_reference must name one of the switching surfaces or walls");
  }
  for (const auto& g : surfaces) {
    if (g.kind == SurfaceKind::kReset && g.direction != 1 && g.direction != -1) {
      fail("reset guard '" + g.name + "' needs a direction of +1 or -1");
    }
    if (g.filippov && g.kind != SurfaceKind::kJump) {
      fail("surface '" + g.name + "' allows sliding but is not a jump surface");
    }
  }
  if (phase_reference.direction != 1 && phase_reference.direction != -1) {
    fail("phase_reference direction must be +1 or -1");
  }
  for (const auto& panel : plot_panels) {
    for (const auto& s : panel) {
      if (StateIndex(s) < 0) fail("plot panel names unknown state '" + s + "'");
    }
  }
}

const char* ToString(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::kJump: return "jump";
    case SurfaceKind::kKink: return "kink";
    case SurfaceKind::kMarker: return "marker";
    case SurfaceKind::kReset: return "reset";
  }
  return "?";
}

bool ModelSpec::HasResets() const {
  for (const auto& g : surfaces) {
    if (g.kind == SurfaceKind::kReset) return true;
  }
  return false;
}

}  // namespace nsprc
