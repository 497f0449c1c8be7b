// The cheaper cuts of a model's evaluation give exactly what the full ones give: all surfaces at
// once (HybridModel::Surfaces) against each Surface, and a few entries of the field
// (FreeFieldRows) against FreeField, to the last bit, at random states on random sides, for a
// compiled model (the defaults), a model file and a network (their own programs).

#include <gtest/gtest.h>

#include <random>

#include "models/registry.h"
#include "models/sns_chain/sns_chain.h"
#include "nsprc/model_file/file_model.h"

namespace nsprc {
namespace {

void ExpectCutsAreExact(const HybridModel& model) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = model.num_states();
  for (int trial = 0; trial < 20; ++trial) {
    Vector x = model.InitialState();
    for (int i = 0; i < n; ++i) x[i] += u(rng) * (2.0 + std::abs(x[i]));
    DiscreteState d = model.DiscreteAt(x);
    for (auto& side : d.side) side = (rng() & 1) ? 1 : -1;

    std::vector<double> all(model.num_surfaces());
    model.Surfaces(d, x.data(), all.data());
    for (int k = 0; k < model.num_surfaces(); ++k) {
      EXPECT_EQ(all[k], model.Surface(k, d, x.data())) << "surface " << k;
    }

    Vector f(n);
    model.FreeField(d, x.data(), f.data());
    std::vector<int> rows;
    for (int i = n - 1; i >= 0; i -= 1 + static_cast<int>(rng() % 3)) rows.push_back(i);
    std::vector<double> values(rows.size());
    model.FreeFieldRows(d, x.data(), rows, values.data());
    for (size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(values[i], f[rows[i]]) << "row " << rows[i];
  }
}

TEST(EvaluationCuts, CompiledModel) { ExpectCutsAreExact(*MakeBuiltinModel("sns-hip")); }

TEST(EvaluationCuts, ModelFile) {
  ExpectCutsAreExact(*LoadModelFile(std::string(NSPRC_SOURCE_DIR) + "/models/sns_hip/sns_hip.toml"));
}

TEST(EvaluationCuts, Network) {
  ExpectCutsAreExact(*ModelFromNetwork(CompileNetworkText(SnsChainNetworkText(3), "chain.toml")));
}

}  // namespace
}  // namespace nsprc
