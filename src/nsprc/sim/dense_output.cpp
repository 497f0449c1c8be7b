#include "nsprc/sim/dense_output.h"

#include <algorithm>
#include <utility>

namespace nsprc {

void DenseOutput::Append(double t_begin, double t_end, int order, const double* coefficients) {
  const ChunkedDoubles::Position at =
      coefficients_.Append(coefficients, static_cast<std::size_t>(order + 1) * n_);
  const size_t pieces = t_begin_.size();
  try {
    t_begin_.push_back(t_begin);
    t_end_.push_back(t_end);
    order_.push_back(order);
    where_.push_back(at);
  } catch (...) {  // a failed append leaves the record as it was (its coefficients unreferenced)
    t_begin_.resize(pieces);
    t_end_.resize(pieces);
    order_.resize(pieces);
    where_.resize(pieces);
    throw;
  }
}

DenseOutput DenseOutput::Slice(int first, int end) const {
  DenseOutput slice(n_);
  slice.t_begin_.assign(t_begin_.begin() + first, t_begin_.begin() + end);
  slice.t_end_.assign(t_end_.begin() + first, t_end_.begin() + end);
  slice.order_.assign(order_.begin() + first, order_.begin() + end);
  slice.where_.assign(where_.begin() + first, where_.begin() + end);
  slice.coefficients_ = ChunkedDoubles::ViewOf(coefficients_);
  return slice;
}

void DenseOutput::Reverse() {
  std::reverse(t_begin_.begin(), t_begin_.end());
  std::reverse(t_end_.begin(), t_end_.end());
  std::reverse(order_.begin(), order_.end());
  std::reverse(where_.begin(), where_.end());
}

int DenseOutput::FindPiece(double t, int first, int last) const {
  // First piece whose end is >= t; pieces are contiguous and ordered in time.
  const auto begin = t_end_.begin() + first;
  const auto end = t_end_.begin() + last;
  const auto it = std::lower_bound(begin, end, t);
  if (it == end) return last - 1;
  return static_cast<int>(it - t_end_.begin());
}

void DenseOutput::Evaluate(int piece, double t, double* x) const {
  const double s = t - t_end_[piece];
  const int q = order_[piece];
  const double* c = Coefficients(piece);
  for (int i = 0; i < n_; ++i) {
    double v = c[q * n_ + i];
    for (int k = q - 1; k >= 0; --k) v = v * s + c[k * n_ + i];  // Horner
    x[i] = v;
  }
}

void DenseOutput::EvaluateDerivative(int piece, double t, double* dxdt) const {
  const double s = t - t_end_[piece];
  const int q = order_[piece];
  const double* c = Coefficients(piece);
  for (int i = 0; i < n_; ++i) {
    double v = q * c[q * n_ + i];
    for (int k = q - 1; k >= 1; --k) v = v * s + k * c[k * n_ + i];
    dxdt[i] = q >= 1 ? v : 0.0;
  }
}

}  // namespace nsprc
