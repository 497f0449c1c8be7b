#pragma once

#include <cmath>
#include <utility>

#include <Eigen/Core>

namespace nsprc {

// exp(A) for a small fixed-size matrix: Higham's scaling and squaring with Pade approximants
// (SIAM J. Matrix Anal. Appl. 26 (2005) 1179-1193), the degrees and thresholds of Eigen's
// MatrixExponential, with coefficient-based products and an unblocked LU solve. At 8 x 8 Eigen
// takes its blocked GEMM and triangular-solve paths, which cost twice as much as the arithmetic.
template <class M>
class SmallMatrixExp {
 public:
  // out = exp(a); out must not alias a.
  void Compute(const M& a, M& out) {
    const double l1norm = a.cwiseAbs().colwise().sum().maxCoeff();
    int squarings = 0;
    if (l1norm < 1.495585217958292e-002) {
      Pade3(a);
    } else if (l1norm < 2.539398330063230e-001) {
      Pade5(a);
    } else if (l1norm < 9.504178996162932e-001) {
      Pade7(a);
    } else if (l1norm < 2.097847961257068e+000) {
      Pade9(a);
    } else {
      std::frexp(l1norm / 5.371920351148152, &squarings);
      if (squarings < 0) squarings = 0;
      scaled_ = a * std::ldexp(1.0, -squarings);
      Pade13(scaled_);
    }
    // exp(A) ~ (V - U)^-1 (V + U).
    denominator_ = v_ - u_;
    out = v_ + u_;
    Solve(denominator_, out);
    for (int i = 0; i < squarings; ++i) {
      square_.noalias() = out.lazyProduct(out);
      out = square_;
    }
  }

 private:
  void Pade3(const M& a) {
    const double b[] = {120., 60., 12., 1.};
    a2_.noalias() = a.lazyProduct(a);
    tmp_ = b[3] * a2_;
    tmp_.diagonal().array() += b[1];
    u_.noalias() = a.lazyProduct(tmp_);
    v_ = b[2] * a2_;
    v_.diagonal().array() += b[0];
  }
  void Pade5(const M& a) {
    const double b[] = {30240., 15120., 3360., 420., 30., 1.};
    a2_.noalias() = a.lazyProduct(a);
    a4_.noalias() = a2_.lazyProduct(a2_);
    tmp_ = b[5] * a4_ + b[3] * a2_;
    tmp_.diagonal().array() += b[1];
    u_.noalias() = a.lazyProduct(tmp_);
    v_ = b[4] * a4_ + b[2] * a2_;
    v_.diagonal().array() += b[0];
  }
  void Pade7(const M& a) {
    const double b[] = {17297280., 8648640., 1995840., 277200., 25200., 1512., 56., 1.};
    a2_.noalias() = a.lazyProduct(a);
    a4_.noalias() = a2_.lazyProduct(a2_);
    a6_.noalias() = a4_.lazyProduct(a2_);
    tmp_ = b[7] * a6_ + b[5] * a4_ + b[3] * a2_;
    tmp_.diagonal().array() += b[1];
    u_.noalias() = a.lazyProduct(tmp_);
    v_ = b[6] * a6_ + b[4] * a4_ + b[2] * a2_;
    v_.diagonal().array() += b[0];
  }
  void Pade9(const M& a) {
    const double b[] = {17643225600., 8821612800., 2075673600., 302702400., 30270240.,
                        2162160.,     110880.,     3960.,       90.,        1.};
    a2_.noalias() = a.lazyProduct(a);
    a4_.noalias() = a2_.lazyProduct(a2_);
    a6_.noalias() = a4_.lazyProduct(a2_);
    a8_.noalias() = a6_.lazyProduct(a2_);
    tmp_ = b[9] * a8_ + b[7] * a6_ + b[5] * a4_ + b[3] * a2_;
    tmp_.diagonal().array() += b[1];
    u_.noalias() = a.lazyProduct(tmp_);
    v_ = b[8] * a8_ + b[6] * a6_ + b[4] * a4_ + b[2] * a2_;
    v_.diagonal().array() += b[0];
  }
  void Pade13(const M& a) {
    const double b[] = {64764752532480000., 32382376266240000., 7771770303897600.,
                        1187353796428800.,  129060195264000.,   10559470521600.,
                        670442572800.,      33522128640.,       1323241920.,
                        40840800.,          960960.,            16380.,
                        182.,               1.};
    a2_.noalias() = a.lazyProduct(a);
    a4_.noalias() = a2_.lazyProduct(a2_);
    a6_.noalias() = a4_.lazyProduct(a2_);
    v_ = b[13] * a6_ + b[11] * a4_ + b[9] * a2_;
    tmp_.noalias() = a6_.lazyProduct(v_);
    tmp_ += b[7] * a6_ + b[5] * a4_ + b[3] * a2_;
    tmp_.diagonal().array() += b[1];
    u_.noalias() = a.lazyProduct(tmp_);
    tmp_ = b[12] * a6_ + b[10] * a4_ + b[8] * a2_;
    v_.noalias() = a6_.lazyProduct(tmp_);
    v_ += b[6] * a6_ + b[4] * a4_ + b[2] * a2_;
    v_.diagonal().array() += b[0];
  }

  // x <- d^-1 x by Gaussian elimination with partial pivoting (d is overwritten). Every update
  // is a rank-one update of the whole fixed-size matrix (zeros where it must not act): unrolled
  // and vectorised, several times faster than updates of the shrinking trailing blocks.
  static void Solve(M& d, M& x) {
    constexpr int n = M::RowsAtCompileTime;
    using Column = Eigen::Matrix<double, n, 1>;
    Column l;
    for (int k = 0; k < n; ++k) {
      int pivot = k;
      for (int i = k + 1; i < n; ++i) {
        if (std::abs(d(i, k)) > std::abs(d(pivot, k))) pivot = i;
      }
      if (pivot != k) {
        d.row(k).swap(d.row(pivot));
        x.row(k).swap(x.row(pivot));
      }
      const double inverse = 1.0 / d(k, k);
      for (int i = 0; i < n; ++i) l(i) = i > k ? d(i, k) * inverse : 0.0;
      d.noalias() -= l * d.row(k);
      x.noalias() -= l * x.row(k);
    }
    for (int k = n - 1; k >= 0; --k) {  // back substitution on the upper triangle
      x.row(k) /= d(k, k);
      for (int i = 0; i < n; ++i) l(i) = i < k ? d(i, k) : 0.0;
      x.noalias() -= l * x.row(k);
    }
  }

  M a2_, a4_, a6_, a8_, tmp_, u_, v_, scaled_, denominator_, square_;
};

}  // namespace nsprc
