// AutoDiffModel refuses equations whose declared counts (the sizes of the enums that index x, p,
// surfaces, walls and choices) differ from their spec's lists: such a model would read the wrong
// state or parameter silently.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "models/registry.h"
#include "nsprc/model/autodiff_model.h"

namespace nsprc {
namespace {

enum State { kX, kY, kNumStates };
enum Parameter { kRate, kNumParameters };

// x' = -rate x, y' = -rate y, with counts taken from the enums above (or deliberately off).
template <int kStates, int kParameters, int kSurfaces>
struct Decay {
  static constexpr int kNumStates = kStates;
  static constexpr int kNumParameters = kParameters;
  static constexpr int kNumSurfaces = kSurfaces;
  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "decay";
    s.title = "linear decay";
    s.time_unit = "1";
    s.states = {{"x", "1", ""}, {"y", "1", ""}};
    s.parameters = {{"rate", 1.0, "1", ""}};
    s.surfaces = {{"x = 0", SurfaceKind::kMarker, ""}};
    s.phase_reference = {0, +1};
    s.initial_state = {1.0, 1.0};
    return s;
  }
  template <class T>
  void Field(const DiscreteState&, const T* x, const T* p, T* f) const {
    f[kX] = -p[kRate] * x[kX];
    f[kY] = -p[kRate] * x[kY];
  }
  template <class T>
  T Surface(int, const DiscreteState&, const T* x, const T*) const {
    return x[kX];
  }
};

std::string ConstructionError(auto make) {
  try {
    make();
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "";
}

TEST(SpecCounts, MatchingCountsBuild) {
  const AutoDiffModel<Decay<::nsprc::kNumStates, ::nsprc::kNumParameters, 1>> model;
  EXPECT_EQ(model.num_states(), 2);
}

TEST(SpecCounts, AMismatchedSpecIsRefusedNamingTheList) {
  // A third state added to the enum but not to the spec.
  EXPECT_EQ(ConstructionError([] { AutoDiffModel<Decay<3, 1, 1>>(); }),
            "model 'decay': its equations index 3 states but its spec lists 2");
  EXPECT_EQ(ConstructionError([] { AutoDiffModel<Decay<2, 2, 1>>(); }),
            "model 'decay': its equations index 2 parameters but its spec lists 1");
  EXPECT_EQ(ConstructionError([] { AutoDiffModel<Decay<2, 1, 0>>(); }),
            "model 'decay': its equations index 0 switching surfaces but its spec lists 1");
}

// The built-in models declare their enums' counts, and they match.
TEST(SpecCounts, BuiltInModelsBuild) {
  for (const char* name : {"sns-hip", "stuart-landau", "square-walls"}) {
    EXPECT_NO_THROW(MakeBuiltinModel(name)) << name;
  }
}

}  // namespace
}  // namespace nsprc
