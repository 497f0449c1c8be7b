// The structure a Jacobian declares holds every entry it can make nonzero: at random states on
// random sides of a network, free and sliding along its walls (a tilted one too, whose projection
// mixes two rows), each entry of the active field's Jacobian outside
// ActiveField::JacobianStructure is exactly 0; a compiled model declares none.

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include <fstream>

#include "models/registry.h"
#include "models/sns_chain/sns_chain.h"
#include "nsprc/model/active_field.h"
#include "nsprc/model_file/file_model.h"
#include "test_util.h"

namespace nsprc {
namespace {

void ExpectStructureHolds(const HybridModel& model_ref) {
  const HybridModel* model = &model_ref;
  const int n = model->num_states();
  ASSERT_GE(model->num_walls(), 1);
  ActiveField active(*model);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix j(n, n);
  for (int trial = 0; trial < 40; ++trial) {
    Vector x = model->InitialState();
    for (int i = 0; i < n; ++i) x[i] += u(rng) * (1.0 + std::abs(x[i]));
    DiscreteState d = model->DiscreteAt(x);
    for (auto& side : d.side) side = (rng() & 1) ? 1 : -1;
    // Half the trials slide along some walls (their normals' rows are projected).
    for (auto& sliding : d.sliding) sliding = trial % 2 == 1 && (rng() % 3 == 0);
    active.Jacobian(d, x.data(), j.data());
    const std::vector<std::vector<int>>* structure = active.JacobianStructure(d, x.data());
    ASSERT_NE(structure, nullptr);
    size_t declared = 0;
    for (int c = 0; c < n; ++c) {
      const std::vector<int>& rows = (*structure)[c];
      declared += rows.size();
      for (int r = 0; r < n; ++r) {
        if (!std::binary_search(rows.begin(), rows.end(), r)) {
          EXPECT_EQ(j(r, c), 0.0) << "entry (" << r << ", " << c << "), trial " << trial;
        }
      }
    }
    EXPECT_LT(declared, static_cast<size_t>(n) * n);  // a structure, not every entry
  }
}

TEST(JacobianStructure, HoldsEveryNonzeroOfTheActiveJacobian) {
  ExpectStructureHolds(*ModelFromNetwork(CompileNetworkText(SnsChainNetworkText(3), "chain.toml")));
}

TEST(JacobianStructure, HoldsWhereATiltedWallMixesRows) {
  const auto folder = testing::FreshTempPath("structure", "tilted");
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "tilted.toml") << R"(format = "nsprc-model 1"
name = "tilted"
state = [ { name = "x", init = 0.1 }, { name = "y", init = 0.2 }, { name = "w", init = 0.3 } ]
[[walls]]
name = "x + y <= 1"
c = "1 - x - y"
[dynamics]
equations = """
x' = y
y' = -x + w * x
w' = -w
"""
[phase]
surface = "x > 0"
direction = "rising"
)";
  std::ofstream(folder / "pair.toml") << R"(format = "nsprc-network 1"
name = "pair"
[instances.a]
model = "tilted.toml"
[instances.b]
model = "tilted.toml"
[parameters]
k = { value = 0.1 }
[[coupling]]
name = "a_to_b"
target = "b.w"
term = "k * a.x"
)";
  ExpectStructureHolds(*LoadModelFile((folder / "pair.toml").string()));
}

TEST(JacobianStructure, ACompiledModelDeclaresNone) {
  EXPECT_EQ(MakeBuiltinModel("sns-hip")->FreeJacobianStructure(), nullptr);
}

}  // namespace
}  // namespace nsprc
