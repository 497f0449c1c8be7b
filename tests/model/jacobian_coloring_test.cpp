// Compressed Jacobians: a colouring never gives one colour to two columns that share a row, a
// network of N joints needs a few colours whatever N, and its compressed Jacobian is the
// field's derivative (central differences).

#include <gtest/gtest.h>

#include <random>

#include "models/sns_chain/sns_chain.h"
#include "nsprc/model/jacobian_coloring.h"
#include "nsprc/model_file/file_model.h"

namespace nsprc {
namespace {

void ExpectValid(const JacobianColoring& c, const std::vector<std::vector<int>>& rows) {
  for (const auto& columns : rows) {
    for (size_t a = 0; a < columns.size(); ++a) {
      for (size_t b = a + 1; b < columns.size(); ++b) {
        EXPECT_NE(c.color[columns[a]], c.color[columns[b]])
            << "columns " << columns[a] << " and " << columns[b];
      }
    }
  }
}

TEST(JacobianColoring, BlocksShareColoursAndDenseRowsDoNot) {
  // Three dense 2 x 2 blocks: two colours. A dense row on top: every column its own.
  std::vector<std::vector<int>> rows = {{0, 1}, {0, 1}, {2, 3}, {2, 3}, {4, 5}, {4, 5}};
  JacobianColoring blocks = JacobianColoring::FromRows(6, rows);
  EXPECT_EQ(blocks.colors, 2);
  ExpectValid(blocks, rows);
  EXPECT_EQ(blocks.column_rows[3], (std::vector<int>{2, 3}));
  rows.push_back({0, 1, 2, 3, 4, 5});
  JacobianColoring dense = JacobianColoring::FromRows(6, rows);
  EXPECT_EQ(dense.colors, 6);
  ExpectValid(dense, rows);
}

// The compressed Jacobian of `compiled` at a random state against central differences.
void ExpectCompressedJacobianIsTheDerivative(const model_file::CompiledNetwork& compiled,
                                             int min_colors, int max_colors) {
  const int n = static_cast<int>(compiled.composite.spec.states.size());
  const auto rows = compiled.composite.field.OutputStates(n);
  const JacobianColoring coloring = JacobianColoring::FromRows(n, rows);
  ExpectValid(coloring, rows);
  // The compressed path is taken, with derivative vectors of the size aimed at.
  EXPECT_GE(coloring.colors, min_colors) << "of " << n << " states";
  EXPECT_LE(coloring.colors, max_colors) << "of " << n << " states";
  const auto network = ModelFromNetwork(compiled);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector x = network->InitialState();
  for (int i = 0; i < n; ++i) x[i] += u(rng) * (1.0 + 0.1 * std::abs(x[i]));
  const DiscreteState d = network->DiscreteAt(x);
  Matrix jacobian(n, n);
  network->FreeJacobian(d, x.data(), jacobian.data());
  Vector plus(n), minus(n);
  for (int j = 0; j < n; ++j) {
    const double h = 1e-6 * (1.0 + std::abs(x[j]));
    Vector xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    network->FreeField(d, xp.data(), plus.data());
    network->FreeField(d, xm.data(), minus.data());
    const Vector difference = (plus - minus) / (2 * h);
    for (int r = 0; r < n; ++r) {
      EXPECT_NEAR(jacobian(r, j), difference[r], 1e-5 * (1.0 + std::abs(difference[r])))
          << "row " << r << ", column " << j;
    }
  }
}

// Stuart-Landau oscillators, each pulled towards every other one's x by the `pull` of them after
// it: more colours as each row reads more instances.
std::string RingText(int instances, int pull) {
  std::string text = "format = \"nsprc-network 1\"\nname = \"ring\"\n";
  for (int i = 0; i < instances; ++i) {
    text += "[instances.o" + std::to_string(i) + "]\nmodel = \"stuart-landau\"\ninit = { x = " +
            std::to_string(0.1 * i - 0.5) + " }\n";
  }
  text += "[parameters]\nk = 0.01\n";
  for (int i = 0; i < instances; ++i) {
    for (int step = 1; step <= pull; ++step) {
      const std::string to = "o" + std::to_string(i);
      const std::string from = "o" + std::to_string((i + step) % instances);
      text += "[[coupling]]\nname = \"" + from + "_" + to + "\"\ntarget = \"" + to +
              ".x\"\nterm = \"k*(" + from + ".x - " + to + ".x)\"\n";
    }
  }
  return text;
}

TEST(JacobianColoring, ChainJacobianFromFewColoursIsTheFieldsDerivative) {
  ExpectCompressedJacobianIsTheDerivative(CompileNetworkText(SnsChainNetworkText(6), "chain.toml"),
                                          1, 4);
}

TEST(JacobianColoring, CompressedJacobiansOfEverySizeAreTheFieldsDerivative) {
  // Up to 4, up to 8 and more colours: each size of derivative vector.
  ExpectCompressedJacobianIsTheDerivative(CompileNetworkText(RingText(12, 4), "ring.toml"), 5, 8);
  ExpectCompressedJacobianIsTheDerivative(CompileNetworkText(RingText(16, 9), "ring.toml"), 9, 31);
}

}  // namespace
}  // namespace nsprc
