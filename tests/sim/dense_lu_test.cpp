// The dense LU CVODES solves with gives SUNDIALS' own dense solver's results bit for bit, on a
// nearly block-diagonal matrix (as a network's) whose zeros it skips, and on a full one.

#include <gtest/gtest.h>

#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "nsprc/sim/internal/sundials_kernels.h"

namespace nsprc {
namespace {

// A x = b solved by `solver` on a fresh copy of the n x n column-major `a`.
std::vector<double> SolveWith(SUNLinearSolver solver, SUNContext context, int n,
                              const std::vector<double>& a, const std::vector<double>& b) {
  SUNMatrix m = SUNDenseMatrix(n, n, context);
  N_Vector x = N_VNew_Serial(n, context), rhs = N_VNew_Serial(n, context);
  std::copy(a.begin(), a.end(), SM_DATA_D(m));
  std::copy(b.begin(), b.end(), N_VGetArrayPointer(rhs));
  EXPECT_EQ(SUNLinSolInitialize(solver), SUNLS_SUCCESS);
  EXPECT_EQ(SUNLinSolSetup(solver, m), SUNLS_SUCCESS);
  EXPECT_EQ(SUNLinSolSolve(solver, m, x, rhs, 0.0), SUNLS_SUCCESS);
  std::vector<double> out(N_VGetArrayPointer(x), N_VGetArrayPointer(x) + n);
  N_VDestroy(x);
  N_VDestroy(rhs);
  SUNMatDestroy(m);
  return out;
}

enum class Pathways { kNone, kForward, kBothWays };

// Blocks of `block` states on the diagonal, and one entry from each block into the next (and,
// both ways, back into the one before), as pathways between joints; zero elsewhere. Both ways,
// every block's first diagonal entry is zero and some entries are -0: the pivots swap rows.
std::vector<double> NetworkLikeMatrix(int n, int block, Pathways pathways, std::mt19937_64& random) {
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<double> a(static_cast<size_t>(n) * n, 0.0);
  const bool both = pathways == Pathways::kBothWays;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const bool same_block = i / block == j / block;
      const bool forward = pathways != Pathways::kNone && i / block == j / block + 1 &&
                           i % block == 0 && j % block == 2;
      const bool back = both && i / block + 1 == j / block && i % block == 3 && j % block == 1;
      double& entry = a[i + static_cast<size_t>(n) * j];
      if (same_block || forward || back || block >= n) entry = value(random);
      if (both && same_block && i == j && i % block == 0) entry = 0.0;
      if (both && same_block && (i + 2 * j) % 11 == 0) entry = -0.0;
    }
  }
  return a;
}

TEST(DenseLu, SolvesAsSundialsDenseSolverToTheLastBit) {
  SUNContext context = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &context), 0);
  std::mt19937_64 random(7);
  for (const auto& [n, block, pathways] : std::vector<std::tuple<int, int, Pathways>>{
           {56, 7, Pathways::kNone}, {56, 7, Pathways::kForward}, {21, 7, Pathways::kForward},
           {70, 7, Pathways::kBothWays}, {14, 7, Pathways::kBothWays}, {9, 9, Pathways::kNone},
           {1, 1, Pathways::kNone}}) {
    const std::vector<double> a = NetworkLikeMatrix(n, block, pathways, random);
    std::vector<double> b(n);
    for (double& v : b) v = std::uniform_real_distribution<double>(-1.0, 1.0)(random);
    N_Vector y = N_VNew_Serial(n, context);
    SUNMatrix shape = SUNDenseMatrix(n, n, context);
    SUNLinearSolver reference = SUNLinSol_Dense(y, shape, context);
    SUNLinearSolver ours = sundials_kernels::NewDenseSolver(n, context);
    const std::vector<double> expected = SolveWith(reference, context, n, a, b);
    const std::vector<double> got = SolveWith(ours, context, n, a, b);
    for (int i = 0; i < n; ++i) {  // the bits: -0 is not +0
      EXPECT_EQ(std::bit_cast<std::uint64_t>(got[i]), std::bit_cast<std::uint64_t>(expected[i]))
          << "n = " << n << ", entry " << i << ": " << got[i] << " against " << expected[i];
    }
    SUNLinSolFree(reference);
    SUNLinSolFree(ours);
    SUNMatDestroy(shape);
    N_VDestroy(y);
  }
  SUNContext_Free(&context);
}

TEST(DenseLu, ReportsASingularMatrix) {
  SUNContext context = nullptr;
  ASSERT_EQ(SUNContext_Create(nullptr, &context), 0);
  SUNMatrix m = SUNDenseMatrix(2, 2, context);
  SM_DATA_D(m)[0] = 1.0;  // column 1 is zero
  SM_DATA_D(m)[1] = 2.0;
  SM_DATA_D(m)[2] = 0.0;
  SM_DATA_D(m)[3] = 0.0;
  SUNLinearSolver ours = sundials_kernels::NewDenseSolver(2, context);
  EXPECT_EQ(SUNLinSolSetup(ours, m), SUNLS_LUFACT_FAIL);
  EXPECT_EQ(SUNLinSolLastFlag(ours), 2);
  SUNLinSolFree(ours);
  SUNMatDestroy(m);
  SUNContext_Free(&context);
}

}  // namespace
}  // namespace nsprc
