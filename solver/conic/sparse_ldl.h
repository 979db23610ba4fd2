#pragma once

#include <vector>

namespace vertiplan::conic {

// Up-looking sparse LDL' factorisation of a symmetric quasi-definite matrix
// given by its upper triangle (CSC, already permuted, every diagonal entry
// structurally present). Analyze() computes the elimination tree and the
// column counts once and allocates everything; Factor() and Solve() do not
// allocate. Pivots are never exchanged: a pivot whose sign disagrees with the
// expected one (or is tiny) is replaced by sign * delta (dynamic
// regularisation).
class SparseLdl {
 public:
  // Returns false if the pattern is not upper triangular.
  bool Analyze(int n, const int* col_ptr, const int* row_idx);

  // values: entries in the pattern given to Analyze. signs: +1 / -1 expected
  // sign of each pivot. Returns the number of regularised pivots, or -1 on a
  // non-finite pivot.
  int Factor(const double* values, const signed char* signs, double eps,
             double delta);

  // x := (L D L')^-1 x.
  void Solve(double* x) const;

  int dim() const { return n_; }
  long factor_nnz() const { return static_cast<long>(li_.size()); }
  const std::vector<double>& d() const { return d_; }

 private:
  int n_ = 0;
  const int* ap_ = nullptr;
  const int* ai_ = nullptr;
  std::vector<int> etree_, lnz_, lp_, li_;
  std::vector<double> lx_, d_, dinv_;
  std::vector<int> iwork_, yidx_, elim_, next_;
  std::vector<char> marker_;
  std::vector<double> y_;
};

}  // namespace vertiplan::conic
