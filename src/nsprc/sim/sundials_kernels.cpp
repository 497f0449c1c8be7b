#include "nsprc/sim/internal/sundials_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

namespace nsprc::sundials_kernels {


realtype* Data(N_Vector v) { return NV_DATA_S(v); }
sunindextype Size(N_Vector v) { return NV_LENGTH_S(v); }

// z = a x + b y, rounded as N_VLinearSum_Serial rounds it: a (x + y) if a = b, a (x - y) if
// a = -b; its other special cases (a or b = +-1, z aliasing x or y) round as the general formula.
void LinearSum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const realtype *xd = Data(x), *yd = Data(y);
  realtype* zd = Data(z);
  const sunindextype n = Size(x);
  if (a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

void Const(realtype c, N_Vector z) {
  realtype* zd = Data(z);
  const sunindextype n = Size(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

void Scale(realtype c, N_Vector x, N_Vector z) {
  const realtype* xd = Data(x);
  realtype* zd = Data(z);
  const sunindextype n = Size(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}

void Abs(N_Vector x, N_Vector z) {
  const realtype* xd = Data(x);
  realtype* zd = Data(z);
  const sunindextype n = Size(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::abs(xd[i]);
}

void Inv(N_Vector x, N_Vector z) {
  const realtype* xd = Data(x);
  realtype* zd = Data(z);
  const sunindextype n = Size(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void AddConst(N_Vector x, realtype b, N_Vector z) {
  const realtype* xd = Data(x);
  realtype* zd = Data(z);
  const sunindextype n = Size(x);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

realtype WSqrSumLocal(N_Vector x, N_Vector w) {
  const realtype *xd = Data(x), *wd = Data(w);
  const sunindextype n = Size(x);
  realtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const realtype p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

realtype WrmsNorm(N_Vector x, N_Vector w) {
  const realtype mean = WSqrSumLocal(x, w) / Size(x);
  return mean <= 0 ? 0.0 : std::sqrt(mean);
}

// The same without the terms whose coefficient is zero: CVodeGetDky at a step's end weights all
// of the Nordsieck array but one column by zero (a recorded step asks for q + 1 derivatives). A
// zero term changes no finite sum, except that of zeros by its sign.
static int SparseLinearCombination(int nvec, realtype* c, N_Vector* x, N_Vector z) {
  int first = 0;
  while (first < nvec - 1 && c[first] == 0) ++first;
  Scale(c[first], x[first], z);  // z may be X[0]: its term is this one or a zero one
  realtype* zd = Data(z);
  const sunindextype n = Size(z);
  for (int i = first + 1; i < nvec; ++i) {
    if (c[i] == 0) continue;
    const realtype* xd = Data(x[i]);
    for (sunindextype j = 0; j < n; ++j) zd[j] += c[i] * xd[j];
  }
  return 0;
}

// z = sum c_i X_i, summed from i = 0 (z may be X[0]).
int LinearCombination(int nvec, realtype* c, N_Vector* x, N_Vector z) {
  if (nvec < 1) return -1;
  if (std::find(c, c + nvec, 0.0) != c + nvec) return SparseLinearCombination(nvec, c, x, z);
  if (nvec == 1) return Scale(c[0], x[0], z), 0;
  if (nvec == 2) return LinearSum(c[0], x[0], c[1], x[1], z), 0;
  realtype* zd = Data(z);
  const realtype* x0 = Data(x[0]);
  const sunindextype n = Size(z);
  for (sunindextype j = 0; j < n; ++j) zd[j] = c[0] * x0[j];
  for (int i = 1; i < nvec; ++i) {
    const realtype* xd = Data(x[i]);
    for (sunindextype j = 0; j < n; ++j) zd[j] += c[i] * xd[j];
  }
  return 0;
}

// Z_i = a_i x + Y_i.
int ScaleAddMulti(int nvec, realtype* a, N_Vector x, N_Vector* y, N_Vector* z) {
  if (nvec < 1) return -1;
  if (nvec == 1) return LinearSum(a[0], x, 1.0, y[0], z[0]), 0;
  const realtype* xd = Data(x);
  const sunindextype n = Size(x);
  for (int i = 0; i < nvec; ++i) {
    const realtype* yd = Data(y[i]);
    realtype* zd = Data(z[i]);
    for (sunindextype j = 0; j < n; ++j) zd[j] = a[i] * xd[j] + yd[j];
  }
  return 0;
}

// Z_i = c_i X_i.
int ScaleVectorArray(int nvec, realtype* c, N_Vector* x, N_Vector* z) {
  if (nvec < 1) return -1;
  for (int i = 0; i < nvec; ++i) Scale(c[i], x[i], z[i]);
  return 0;
}

void UseForVector(N_Vector v) {
  v->ops->nvlinearsum = &LinearSum;
  v->ops->nvconst = &Const;
  v->ops->nvscale = &Scale;
  v->ops->nvabs = &Abs;
  v->ops->nvinv = &Inv;
  v->ops->nvaddconst = &AddConst;
  v->ops->nvwsqrsumlocal = &WSqrSumLocal;
  v->ops->nvwrmsnorm = &WrmsNorm;
  v->ops->nvlinearcombination = &LinearCombination;
  v->ops->nvscaleaddmulti = &ScaleAddMulti;
  v->ops->nvscalevectorarray = &ScaleVectorArray;
}

int CopyMatrix(SUNMatrix a, SUNMatrix b) {
  std::memcpy(SM_DATA_D(b), SM_DATA_D(a), sizeof(realtype) * SM_LDATA_D(a));
  return SUNMAT_SUCCESS;
}

// A = c A + I.
int ScaleAddIdentity(realtype c, SUNMatrix a) {
  for (sunindextype j = 0; j < SM_COLUMNS_D(a); ++j) {
    realtype* column = SM_COLUMN_D(a, j);
    for (sunindextype i = 0; i < SM_ROWS_D(a); ++i) column[i] *= c;
    column[j] += 1.0;
  }
  return SUNMAT_SUCCESS;
}

void UseForMatrix(SUNMatrix a);

SUNMatrix CloneMatrix(SUNMatrix a) {
  SUNMatrix b = SUNMatClone_Dense(a);
  if (b) UseForMatrix(b);
  return b;
}

void UseForMatrix(SUNMatrix a) {
  a->ops->copy = &CopyMatrix;
  a->ops->scaleaddi = &ScaleAddIdentity;
  a->ops->clone = &CloneMatrix;
}

// The dense LU CVODES solves its Newton systems with. A network's Jacobian is nearly block
// diagonal, and so are its factors (partial pivoting never picks a zero): each column's nonzero
// range is kept, so a factorisation and a solve cost the blocks' size, not n^3 and n^2. Skipping
// exact zeros leaves every sum as SUNDlsMat_denseGETRF/GETRS form it.
struct DenseLu {
  explicit DenseLu(sunindextype n)
      : n(n), pivots(n), lower_end(n), upper_begin(n), first(n), end(n) {}
  sunindextype n;
  std::vector<sunindextype> pivots;
  std::vector<sunindextype> lower_end;    // column k of L is zero from this row on
  std::vector<sunindextype> upper_begin;  // column k of U is zero above this row
  // While factoring: column j is zero outside rows [first[j], end[j]) (empty: first >= end).
  std::vector<sunindextype> first, end;
  sunindextype last_flag = 0;
};

DenseLu& Lu(SUNLinearSolver s) { return *static_cast<DenseLu*>(s->content); }

namespace {
// Whether column[i, i + kZeroRun) is all zero (+0 or -0): the bits but the signs, or-ed eight at
// a time in vector registers.
constexpr sunindextype kZeroRun = 8;
inline bool ZeroRun(const realtype* column, sunindextype i) {
  std::uint64_t bits = 0;
  for (sunindextype t = 0; t < kZeroRun; ++t) {
    std::uint64_t b;
    std::memcpy(&b, column + i + t, sizeof b);
    bits |= b << 1;
  }
  return bits == 0;
}
}  // namespace

// One past the last nonzero of column[begin, end), or begin if there is none.
sunindextype EndOfNonzeros(const realtype* column, sunindextype begin, sunindextype end) {
  while (end - begin >= kZeroRun && ZeroRun(column, end - kZeroRun)) end -= kZeroRun;
  while (end > begin && column[end - 1] == 0) --end;
  return end;
}

// The first nonzero of column[begin, end), or end if there is none.
sunindextype FirstNonzero(const realtype* column, sunindextype begin, sunindextype end) {
  while (end - begin >= kZeroRun && ZeroRun(column, begin)) begin += kZeroRun;
  while (begin < end && column[begin] == 0) ++begin;
  return begin;
}

// In-place LU factorisation with partial pivoting of the n x n matrix with columns a, step for
// step as SUNDlsMat_denseGETRF: 0, or k + 1 if column k has no nonzero pivot. Rows outside a
// column's range hold zeros, which the pivot search never picks, a swap of two of them leaves
// unchanged and an elimination step skips; the ranges grow with the swaps and the fill. (With an
// inf or NaN entry, which the Jacobian callback refuses, a skipped 0 * inf would differ.)
sunindextype Factor(realtype** a, DenseLu& lu) {
  const sunindextype n = lu.n;
  for (sunindextype j = 0; j < n; ++j) {
    lu.first[j] = FirstNonzero(a[j], 0, n);
    lu.end[j] = EndOfNonzeros(a[j], lu.first[j], n);
  }
  for (sunindextype k = 0; k < n; ++k) {
    realtype* column_k = a[k];
    const sunindextype rows_end = std::max(lu.end[k], k + 1);
    sunindextype l = k;
    for (sunindextype i = k + 1; i < rows_end; ++i) {
      if (std::abs(column_k[i]) > std::abs(column_k[l])) l = i;
    }
    lu.pivots[k] = l;
    if (column_k[l] == 0) return k + 1;
    if (l != k) {
      for (sunindextype j = 0; j < n; ++j) {
        if (lu.first[j] > l || lu.end[j] <= k) continue;  // zero in rows k to l
        std::swap(a[j][l], a[j][k]);
        lu.first[j] = std::min(lu.first[j], k);
        lu.end[j] = std::max(lu.end[j], l + 1);
      }
    }
    const realtype multiplier = 1.0 / column_k[k];
    const sunindextype end = EndOfNonzeros(column_k, k + 1, rows_end);  // the swap stays inside
    for (sunindextype i = k + 1; i < end; ++i) column_k[i] *= multiplier;
    for (sunindextype j = k + 1; j < n; ++j) {
      if (lu.first[j] > k || lu.end[j] <= k) continue;  // a_kj = 0
      realtype* column_j = a[j];
      const realtype a_kj = column_j[k];
      if (a_kj == 0) continue;
      for (sunindextype i = k + 1; i < end; ++i) column_j[i] -= a_kj * column_k[i];
      lu.end[j] = std::max(lu.end[j], end);
    }
  }
  // Later row swaps move the entries of earlier columns of L: the ranges are read at the end.
  for (sunindextype k = 0; k < n; ++k) {
    lu.lower_end[k] = EndOfNonzeros(a[k], k + 1, std::max(lu.end[k], k + 1));
    lu.upper_begin[k] = FirstNonzero(a[k], std::min(lu.first[k], k), k);
  }
  return 0;
}

// b <- A^-1 b from the factors, as SUNDlsMat_denseGETRS.
void SolveFactored(realtype** a, const DenseLu& lu, realtype* b) {
  const sunindextype n = lu.n;
  for (sunindextype k = 0; k < n; ++k) {
    if (lu.pivots[k] != k) std::swap(b[k], b[lu.pivots[k]]);
  }
  for (sunindextype k = 0; k < n - 1; ++k) {
    for (sunindextype i = k + 1; i < lu.lower_end[k]; ++i) b[i] -= a[k][i] * b[k];
  }
  for (sunindextype k = n - 1; k > 0; --k) {
    b[k] /= a[k][k];
    for (sunindextype i = lu.upper_begin[k]; i < k; ++i) b[i] -= a[k][i] * b[k];
  }
  b[0] /= a[0][0];
}

SUNLinearSolver_Type Type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID Id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int Initialize(SUNLinearSolver s) {
  Lu(s).last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}
int SetupLinearSolver(SUNLinearSolver s, SUNMatrix a) {
  Lu(s).last_flag = Factor(SM_COLS_D(a), Lu(s));
  return Lu(s).last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}
int Solve(SUNLinearSolver s, SUNMatrix a, N_Vector x, N_Vector b, realtype) {
  Scale(1.0, b, x);
  SolveFactored(SM_COLS_D(a), Lu(s), Data(x));
  Lu(s).last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}
sunindextype LastFlag(SUNLinearSolver s) { return Lu(s).last_flag; }
int Free(SUNLinearSolver s) {
  if (!s) return SUNLS_SUCCESS;
  delete &Lu(s);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return SUNLS_SUCCESS;
}

SUNLinearSolver NewDenseSolver(sunindextype n, SUNContext context) {
  SUNLinearSolver s = SUNLinSolNewEmpty(context);
  if (!s) return nullptr;
  s->content = new DenseLu(n);
  s->ops->gettype = &Type;
  s->ops->getid = &Id;
  s->ops->initialize = &Initialize;
  s->ops->setup = &SetupLinearSolver;
  s->ops->solve = &Solve;
  s->ops->lastflag = &LastFlag;
  s->ops->free = &Free;
  return s;
}

}  // namespace nsprc::sundials_kernels
