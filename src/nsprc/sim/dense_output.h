#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "nsprc/sim/chunked_doubles.h"

namespace nsprc {

// Continuous trajectory built from the integrator's own interpolating polynomials: one piece per
// integration step, stored as Taylor coefficients about the piece's end. Its accuracy is the
// integrator's, which is what a backward adjoint sweep along the stored cycle needs.
//
// The coefficients live in chunks that never move (ChunkedDoubles): a period of a 56-state
// network records about 30 MB.
class DenseOutput {
 public:
  DenseOutput() = default;
  explicit DenseOutput(int n) : n_(n) {}

  int dimension() const { return n_; }
  int num_pieces() const { return static_cast<int>(t_begin_.size()); }
  bool empty() const { return t_begin_.empty(); }
  double t_begin(int piece) const { return t_begin_[piece]; }
  double t_end(int piece) const { return t_end_[piece]; }

  // Appends the piece [t_begin, t_end] with coefficients c_k (k = 0..order, each of length n),
  // x(t) = sum_k c_k (t - t_end)^k.
  void Append(double t_begin, double t_end, int order, const double* coefficients);
  // Pieces [first, end), numbered from 0, reading this record's coefficients (a view: this record
  // must outlive it, and may grow meanwhile).
  DenseOutput Slice(int first, int end) const;
  // Reverses the order of the pieces, each keeping its interval and coefficients: a record
  // appended by a backward integration, in decreasing t, becomes ascending as FindPiece needs.
  void Reverse();

  // Index of the piece within [first, last) that contains t (clamped to that range).
  int FindPiece(double t, int first, int last) const;
  int FindPiece(double t) const { return FindPiece(t, 0, num_pieces()); }

  void Evaluate(int piece, double t, double* x) const;
  void EvaluateDerivative(int piece, double t, double* dxdt) const;
  void Evaluate(double t, double* x) const { Evaluate(FindPiece(t), t, x); }

 private:
  const double* Coefficients(int piece) const { return coefficients_.At(where_[piece]); }

  int n_ = 0;
  std::vector<double> t_begin_, t_end_;
  std::vector<int> order_;
  std::vector<ChunkedDoubles::Position> where_;  // each piece's coefficients
  ChunkedDoubles coefficients_;
};

}  // namespace nsprc
