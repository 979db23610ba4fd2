#pragma once

#include <vector>

namespace vertiplan::conic {

// Up-looking sparse LDL' factorisation of a symmetric quasi-definite matrix
// given by its upper triangle (CSC, already permuted, rows sorted within each
// column, every diagonal entry structurally present). Analyze() computes the
// elimination tree, the pattern of L and, for every row k of L, the columns
// it updates and where each entry L(k, c) is stored, once; Factor() then
// walks these lists without any symbolic work, and neither Factor() nor
// Solve() allocates. Pivots are never exchanged: a pivot whose sign disagrees
// with the expected one (or is tiny) is replaced by sign * delta (dynamic
// regularisation).
class SparseLdl {
 public:
  // Returns false if the pattern is not upper triangular with sorted rows and
  // a diagonal entry last in every column.
  bool Analyze(int n, const int* col_ptr, const int* row_idx);

  // values: entries in the pattern given to Analyze. signs: +1 / -1 expected
  // sign of each pivot. A pivot p with sign * p <= eps becomes sign * delta;
  // `relative`: both thresholds are multiplied by max(1, sum of the
  // magnitudes of the terms p was computed from). Returns the number of
  // regularised pivots, or -1 on a non-finite pivot (or terms above 1e200).
  int Factor(const double* values, const signed char* signs, double eps,
             double delta, bool relative = false);

  // x := (L D L')^-1 x.
  void Solve(double* x) const;
  // x := (L D L')^-1 x and y := (L D L')^-1 y in one pass over L.
  void Solve2(double* x, double* y) const;

  int dim() const { return n_; }
  long factor_nnz() const { return static_cast<long>(li_.size()); }
  // Supernodes of L after Analyze(): maximal runs of columns j, j + 1
  // with L(j + 1, j) the first entry below the diagonal and one entry more
  // in column j than in j + 1 (the dense blocks a supernodal kernel would
  // work on).
  int supernodes() const;
  const std::vector<double>& d() const { return d_; }

 private:
  int n_ = 0;
  const int* ap_ = nullptr;
  const int* ai_ = nullptr;
  std::vector<int> lp_, li_;
  // Row k of L: columns rc_[rp_[k] .. rp_[k+1]) in elimination order, entry
  // L(k, rc_[t]) stored at lx_[rpos_[t]].
  std::vector<int> rp_, rc_, rpos_;
  std::vector<double> lx_, d_, dinv_;
  std::vector<double> y_;
};

}  // namespace vertiplan::conic
