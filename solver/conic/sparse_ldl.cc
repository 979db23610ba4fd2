#include "solver/conic/sparse_ldl.h"

#include <algorithm>
#include <cmath>

namespace vertiplan::conic {

bool SparseLdl::Analyze(int n, const int* ap, const int* ai) {
  n_ = n;
  ap_ = ap;
  ai_ = ai;
  std::vector<int> etree(n, -1), lnz(n, 0), flag(n, 0);
  for (int j = 0; j < n; ++j) {
    if (ap[j + 1] <= ap[j] || ai[ap[j + 1] - 1] != j) return false;
    flag[j] = j;
    for (int p = ap[j]; p < ap[j + 1]; ++p) {
      int i = ai[p];
      if (i > j || (p > ap[j] && i <= ai[p - 1])) return false;
      while (flag[i] != j) {
        if (etree[i] == -1) etree[i] = j;
        lnz[i]++;
        flag[i] = j;
        i = etree[i];
      }
    }
  }
  lp_.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) lp_[i + 1] = lp_[i] + lnz[i];
  const int nnz = lp_[n];
  li_.assign(nnz, 0);
  lx_.assign(nnz, 0.0);
  rp_.assign(n + 1, 0);
  rc_.assign(nnz, 0);
  rpos_.assign(nnz, 0);
  d_.assign(n, 0.0);
  dinv_.assign(n, 0.0);
  y_.assign(n, 0.0);
  // Symbolic pass of the up-looking factorisation: the pattern of row k is
  // the union of the elimination-tree paths from the entries of column k,
  // processed in topological order.
  std::vector<int> next(lp_.begin(), lp_.end() - 1), stack(n), elim(n);
  std::vector<char> marker(n, 0);
  int t_out = 0;
  for (int k = 0; k < n; ++k) {
    int top = n;
    for (int p = ap[k]; p < ap[k + 1] - 1; ++p) {
      int len = 0;
      for (int i = ai[p]; i != -1 && i < k && !marker[i]; i = etree[i]) {
        marker[i] = 1;
        elim[len++] = i;
      }
      while (len > 0) stack[--top] = elim[--len];
    }
    rp_[k] = t_out;
    for (int t = top; t < n; ++t) {
      const int c = stack[t];
      marker[c] = 0;
      rc_[t_out] = c;
      rpos_[t_out] = next[c];
      li_[next[c]] = k;
      ++next[c];
      ++t_out;
    }
  }
  rp_[n] = t_out;
  return t_out == nnz;
}

int SparseLdl::Factor(const double* ax, const signed char* signs, double eps,
                      double delta, bool relative) {
  const int n = n_;
  const int* ap = ap_;
  const int* ai = ai_;
  const int* lp = lp_.data();
  const int* li = li_.data();
  const int* rc = rc_.data();
  const int* rpos = rpos_.data();
  double* lx = lx_.data();
  double* y = y_.data();
  double* dinv = dinv_.data();
  int regularised = 0;
  for (int k = 0; k < n; ++k) {
    const int diag = ap[k + 1] - 1;
    for (int p = ap[k]; p < diag; ++p) y[ai[p]] = ax[p];
    double dk = ax[diag];
    // Size of the terms that were summed into dk: the pivot is only known to
    // about 1e-16 * mag.
    double mag = std::abs(dk);
    for (int t = rp_[k]; t < rp_[k + 1]; ++t) {
      const int c = rc[t];
      const int end = rpos[t];
      const double yc = y[c];
      y[c] = 0.0;
      for (int p = lp[c]; p < end; ++p) y[li[p]] -= lx[p] * yc;
      const double lv = yc * dinv[c];
      lx[end] = lv;
      const double upd = yc * lv;
      dk -= upd;
      mag += std::abs(upd);
    }
    if (!std::isfinite(dk) || !(mag < 1e200)) {
      // Leave the work vector clean for the next factorisation.
      for (int i = 0; i < n; ++i) y[i] = 0.0;
      return -1;
    }
    // A pivot of the wrong sign or tiny is replaced by sign * delta; in the
    // relative mode both are scaled by the terms the pivot came from, so a
    // pivot lost in the cancellation of huge terms does not make the next
    // columns of L explode (seen on badly scaled SCP subproblems).
    const double scale = relative ? std::max(1.0, mag) : 1.0;
    if (signs[k] * dk <= eps * scale) {
      dk = signs[k] * delta * scale;
      ++regularised;
    }
    d_[k] = dk;
    dinv[k] = 1.0 / dk;
  }
  return regularised;
}

int SparseLdl::supernodes() const {
  int count = 0;
  for (int j = 0; j < n_; ++j) {
    const int len = lp_[j + 1] - lp_[j];
    const bool joins_next = j + 1 < n_ && len > 0 && li_[lp_[j]] == j + 1 &&
                            len == lp_[j + 2] - lp_[j + 1] + 1;
    if (!joins_next) ++count;
  }
  return count;
}

void SparseLdl::Solve(double* x) const {
  const int n = n_;
  const int* lp = lp_.data();
  const int* li = li_.data();
  const double* lx = lx_.data();
  for (int i = 0; i < n; ++i) {
    const double xi = x[i];
    for (int p = lp[i]; p < lp[i + 1]; ++p) x[li[p]] -= lx[p] * xi;
  }
  // D^-1 is applied as each entry is reached in the backward pass (rows
  // below i are final by then): one pass fewer.
  const double* dinv = dinv_.data();
  for (int i = n - 1; i >= 0; --i) {
    double xi = x[i] * dinv[i];
    for (int p = lp[i]; p < lp[i + 1]; ++p) xi -= lx[p] * x[li[p]];
    x[i] = xi;
  }
}

void SparseLdl::Solve2(double* x, double* y) const {
  const int n = n_;
  const int* lp = lp_.data();
  const int* li = li_.data();
  const double* lx = lx_.data();
  for (int i = 0; i < n; ++i) {
    const double xi = x[i], yi = y[i];
    for (int p = lp[i]; p < lp[i + 1]; ++p) {
      const double l = lx[p];
      const int r = li[p];
      x[r] -= l * xi;
      y[r] -= l * yi;
    }
  }
  const double* dinv = dinv_.data();
  for (int i = n - 1; i >= 0; --i) {
    double xi = x[i] * dinv[i], yi = y[i] * dinv[i];
    for (int p = lp[i]; p < lp[i + 1]; ++p) {
      const double l = lx[p];
      const int r = li[p];
      xi -= l * x[r];
      yi -= l * y[r];
    }
    x[i] = xi;
    y[i] = yi;
  }
}

}  // namespace vertiplan::conic
