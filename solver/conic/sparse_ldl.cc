#include "solver/conic/sparse_ldl.h"

#include <cmath>

namespace vertiplan::conic {

bool SparseLdl::Analyze(int n, const int* ap, const int* ai) {
  n_ = n;
  ap_ = ap;
  ai_ = ai;
  etree_.assign(n, -1);
  lnz_.assign(n, 0);
  iwork_.assign(n, 0);
  for (int j = 0; j < n; ++j) {
    iwork_[j] = j;
    for (int p = ap[j]; p < ap[j + 1]; ++p) {
      int i = ai[p];
      if (i > j) return false;
      while (iwork_[i] != j) {
        if (etree_[i] == -1) etree_[i] = j;
        lnz_[i]++;
        iwork_[i] = j;
        i = etree_[i];
      }
    }
  }
  lp_.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) lp_[i + 1] = lp_[i] + lnz_[i];
  li_.assign(lp_[n], 0);
  lx_.assign(lp_[n], 0.0);
  d_.assign(n, 0.0);
  dinv_.assign(n, 0.0);
  yidx_.assign(n, 0);
  elim_.assign(n, 0);
  next_.assign(n, 0);
  marker_.assign(n, 0);
  y_.assign(n, 0.0);
  return true;
}

int SparseLdl::Factor(const double* ax, const signed char* signs, double eps,
                      double delta) {
  const int n = n_;
  int regularised = 0;
  for (int i = 0; i < n; ++i) {
    next_[i] = lp_[i];
    marker_[i] = 0;
    y_[i] = 0.0;
  }
  for (int k = 0; k < n; ++k) {
    int nnz_y = 0;
    double dk = 0.0;
    for (int p = ap_[k]; p < ap_[k + 1]; ++p) {
      const int b = ai_[p];
      if (b == k) {
        dk = ax[p];
        continue;
      }
      y_[b] = ax[p];
      if (marker_[b]) continue;
      // Walk the elimination tree up to k to get the pattern of row k.
      int ne = 0;
      int next = b;
      while (next != -1 && next < k && !marker_[next]) {
        marker_[next] = 1;
        elim_[ne++] = next;
        next = etree_[next];
      }
      while (ne > 0) yidx_[nnz_y++] = elim_[--ne];
    }
    for (int t = nnz_y - 1; t >= 0; --t) {
      const int c = yidx_[t];
      const int end = next_[c];
      const double yc = y_[c];
      for (int p = lp_[c]; p < end; ++p) y_[li_[p]] -= lx_[p] * yc;
      li_[end] = k;
      const double lv = yc * dinv_[c];
      lx_[end] = lv;
      dk -= yc * lv;
      next_[c] = end + 1;
      y_[c] = 0.0;
      marker_[c] = 0;
    }
    if (!std::isfinite(dk)) return -1;
    if (signs[k] * dk <= eps) {
      dk = signs[k] * delta;
      ++regularised;
    }
    d_[k] = dk;
    dinv_[k] = 1.0 / dk;
  }
  return regularised;
}

void SparseLdl::Solve(double* x) const {
  const int n = n_;
  for (int i = 0; i < n; ++i) {
    const double xi = x[i];
    for (int p = lp_[i]; p < lp_[i + 1]; ++p) x[li_[p]] -= lx_[p] * xi;
  }
  for (int i = 0; i < n; ++i) x[i] *= dinv_[i];
  for (int i = n - 1; i >= 0; --i) {
    double xi = x[i];
    for (int p = lp_[i]; p < lp_[i + 1]; ++p) xi -= lx_[p] * x[li_[p]];
    x[i] = xi;
  }
}

}  // namespace vertiplan::conic
