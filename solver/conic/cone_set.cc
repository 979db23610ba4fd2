#include "solver/conic/cone_set.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vertiplan::conic {

namespace {

double Norm2(const double* x, int k) {
  double s = 0.0;
  for (int i = 0; i < k; ++i) s += x[i] * x[i];
  return std::sqrt(s);
}

double Dot(const double* x, const double* y, int k) {
  double s = 0.0;
  for (int i = 0; i < k; ++i) s += x[i] * y[i];
  return s;
}

// t^2 - ||u||^2 without cancellation; negative outside the cone.
double SocResidual(const double* x, int k) {
  const double nu = Norm2(x + 1, k - 1);
  return (x[0] - nu) * (x[0] + nu);
}

}  // namespace

void ConeSet::Init(const Cones& cones) {
  l_ = cones.nonnegative;
  soc_off_.clear();
  soc_dim_.clear();
  int off = l_;
  for (int k : cones.soc) {
    soc_off_.push_back(off);
    soc_dim_.push_back(k);
    off += k;
  }
  rows_ = off;
  wdiag_.assign(l_, 1.0);
  wsoc_.assign(rows_ - l_, 0.0);
  eta_.assign(soc_dim_.size(), 1.0);
  lambda_.assign(rows_, 0.0);
  SetIdentityScaling();
}

bool ConeSet::IsInterior(const double* x) const {
  for (int i = 0; i < l_; ++i) {
    if (!(x[i] > 0.0)) return false;
  }
  for (size_t c = 0; c < soc_dim_.size(); ++c) {
    const double* xc = x + soc_off_[c];
    if (!(xc[0] > 0.0) || !(SocResidual(xc, soc_dim_[c]) > 0.0)) return false;
  }
  return true;
}

double ConeSet::Margin(const double* x) const {
  double m = std::numeric_limits<double>::infinity();
  for (int i = 0; i < l_; ++i) m = std::min(m, x[i]);
  for (size_t c = 0; c < soc_dim_.size(); ++c) {
    const double* xc = x + soc_off_[c];
    m = std::min(m, xc[0] - Norm2(xc + 1, soc_dim_[c] - 1));
  }
  return m;
}

void ConeSet::AddIdentity(double* x, double a) const {
  for (int i = 0; i < l_; ++i) x[i] += a;
  for (int off : soc_off_) x[off] += a;
}

void ConeSet::ShiftToInterior(double* x) const {
  if (rows_ == 0) return;
  const double margin = Margin(x);
  if (margin <= 0.0) {
    AddIdentity(x, -margin);
    AddIdentity(x, 1.0);
  } else if (margin < 1.0) {
    AddIdentity(x, 1.0 - margin);
  }
}

void ConeSet::SetIdentityScaling() {
  std::fill(wdiag_.begin(), wdiag_.end(), 1.0);
  for (size_t c = 0; c < soc_dim_.size(); ++c) {
    double* w = wsoc_.data() + soc_off_[c] - l_;
    std::fill(w, w + soc_dim_[c], 0.0);
    w[0] = 1.0;
    eta_[c] = 1.0;
  }
}

bool ConeSet::UpdateScaling(const double* s, const double* z) {
  for (int i = 0; i < l_; ++i) {
    if (!(s[i] > 0.0) || !(z[i] > 0.0)) return false;
    wdiag_[i] = std::sqrt(s[i] / z[i]);
    lambda_[i] = std::sqrt(s[i] * z[i]);
  }
  for (size_t c = 0; c < soc_dim_.size(); ++c) {
    const int k = soc_dim_[c];
    const int off = soc_off_[c];
    const double* sc = s + off;
    const double* zc = z + off;
    const double s_res = SocResidual(sc, k);
    const double z_res = SocResidual(zc, k);
    if (!(s_res > 0.0) || !(z_res > 0.0) || !(sc[0] > 0.0) || !(zc[0] > 0.0)) {
      return false;
    }
    const double s_scale = std::sqrt(s_res);
    const double z_scale = std::sqrt(z_res);
    // Normalised points sb, zb on the hyperboloid.
    double sbzb = 0.0;
    for (int i = 0; i < k; ++i) sbzb += (sc[i] / s_scale) * (zc[i] / z_scale);
    const double gamma = std::sqrt(std::max(0.5 * (1.0 + sbzb), 0.0));
    if (!(gamma > 0.0)) return false;
    double* w = wsoc_.data() + off - l_;
    const double inv2g = 1.0 / (2.0 * gamma);
    double w1sq = 0.0;
    for (int i = 1; i < k; ++i) {
      w[i] = (sc[i] / s_scale - zc[i] / z_scale) * inv2g;
      w1sq += w[i] * w[i];
    }
    // Keep w exactly on the hyperboloid w'Jw = 1.
    w[0] = std::sqrt(1.0 + w1sq);
    eta_[c] = std::sqrt(s_scale / z_scale);
    // lambda = (s_res z_res)^(1/4) [gamma; ((gamma + zb0) sb1 + (gamma +
    // sb0) zb1) / (sb0 + zb0 + 2 gamma)].
    const double sb0 = sc[0] / s_scale;
    const double zb0 = zc[0] / z_scale;
    const double root = std::sqrt(s_scale * z_scale);
    double* lam = lambda_.data() + off;
    lam[0] = root * gamma;
    const double denom = sb0 + zb0 + 2.0 * gamma;
    for (int i = 1; i < k; ++i) {
      lam[i] = root *
               ((gamma + zb0) * (sc[i] / s_scale) +
                (gamma + sb0) * (zc[i] / z_scale)) /
               denom;
    }
  }
  return true;
}

void ConeSet::MulW(const double* x, double* y) const {
  for (int i = 0; i < l_; ++i) y[i] = wdiag_[i] * x[i];
  for (size_t c = 0; c < soc_dim_.size(); ++c) {
    const int k = soc_dim_[c];
    const int off = soc_off_[c];
    const double* w = wsoc_.data() + off - l_;
    const double* xc = x + off;
    double* yc = y + off;
    const double eta = eta_[c];
    const double zeta = Dot(w + 1, xc + 1, k - 1);
    const double f = xc[0] + zeta / (1.0 + w[0]);
    yc[0] = eta * (w[0] * xc[0] + zeta);
    for (int i = 1; i < k; ++i) yc[i] = eta * (xc[i] + f * w[i]);
  }
}

void ConeSet::MulWinv(const double* x, double* y) const {
  for (int i = 0; i < l_; ++i) y[i] = x[i] / wdiag_[i];
  for (size_t c = 0; c < soc_dim_.size(); ++c) {
    const int k = soc_dim_[c];
    const int off = soc_off_[c];
    const double* w = wsoc_.data() + off - l_;
    const double* xc = x + off;
    double* yc = y + off;
    const double ieta = 1.0 / eta_[c];
    const double zeta = Dot(w + 1, xc + 1, k - 1);
    const double f = -xc[0] + zeta / (1.0 + w[0]);
    yc[0] = ieta * (w[0] * xc[0] - zeta);
    for (int i = 1; i < k; ++i) yc[i] = ieta * (xc[i] + f * w[i]);
  }
}

double ConeSet::SocH(int c, int r, int col) const {
  const double* w = SocW(c);
  const double e2 = eta_[c] * eta_[c];
  double j = 0.0;
  if (r == col) j = (r == 0) ? 1.0 : -1.0;
  return e2 * (2.0 * w[r] * w[col] - j);
}

bool ConeSet::SocExpansion(int c, double* d, double* u0, double* u1,
                           double* v1) const {
  const double* w = SocW(c);
  const int k = soc_dim_[c];
  double wsq = 0.0;
  for (int i = 0; i < k; ++i) wsq += w[i] * w[i];
  *d = 0.5 / wsq;
  const double u0sq = wsq - *d;
  const double v1den = 2.0 * wsq - 1.0 / wsq;
  if (!(u0sq > 0.0) || !(v1den > 0.0)) return false;
  *u0 = std::sqrt(u0sq);
  *u1 = 2.0 * w[0] / *u0;
  *v1 = std::sqrt(2.0 * (2.0 + 1.0 / wsq) / v1den);
  return true;
}

void ConeSet::Product(const double* x, const double* y, double* w) const {
  for (int i = 0; i < l_; ++i) w[i] = x[i] * y[i];
  for (size_t c = 0; c < soc_dim_.size(); ++c) {
    const int k = soc_dim_[c];
    const int off = soc_off_[c];
    const double* xc = x + off;
    const double* yc = y + off;
    double* wc = w + off;
    const double x0 = xc[0], y0 = yc[0];
    const double dot = Dot(xc, yc, k);
    for (int i = 1; i < k; ++i) wc[i] = x0 * yc[i] + y0 * xc[i];
    wc[0] = dot;
  }
}

void ConeSet::DivideByLambda(const double* v, double* w) const {
  const double* lam = lambda_.data();
  for (int i = 0; i < l_; ++i) w[i] = v[i] / lam[i];
  for (size_t c = 0; c < soc_dim_.size(); ++c) {
    const int k = soc_dim_[c];
    const int off = soc_off_[c];
    const double* lc = lam + off;
    const double* vc = v + off;
    double* wc = w + off;
    const double l1v1 = Dot(lc + 1, vc + 1, k - 1);
    const double res = SocResidual(lc, k);
    const double u0 = (lc[0] * vc[0] - l1v1) / res;
    for (int i = 1; i < k; ++i) wc[i] = (vc[i] - u0 * lc[i]) / lc[0];
    wc[0] = u0;
  }
}

double SocStepLength(const double* x, const double* dx, int k,
                     double alpha_max) {
  double cap = alpha_max;
  // Keep the t-entry positive: rules out the other nappe.
  if (dx[0] < 0.0) cap = std::min(cap, -x[0] / dx[0]);
  double a = dx[0] * dx[0], b = x[0] * dx[0], c = x[0] * x[0];
  for (int i = 1; i < k; ++i) {
    a -= dx[i] * dx[i];
    b -= x[i] * dx[i];
  }
  b *= 2.0;
  c = std::max(0.0, SocResidual(x, k));
  const double disc = b * b - 4.0 * a * c;
  if ((a > 0.0 && b > 0.0) || disc < 0.0) return cap;
  if (a == 0.0) {
    // Linear: b alpha + c >= 0.
    if (b < 0.0) return std::min(cap, -c / b);
    return cap;
  }
  if (c == 0.0) return a >= 0.0 ? cap : 0.0;
  const double sq = std::sqrt(disc);
  const double t = (b >= 0.0) ? (-b - sq) : (-b + sq);
  const double r1 = 2.0 * c / t;
  const double r2 = t / (2.0 * a);
  double r = std::numeric_limits<double>::infinity();
  if (r1 >= 0.0) r = std::min(r, r1);
  if (r2 >= 0.0) r = std::min(r, r2);
  return std::min(cap, r);
}

double ConeSet::StepLength(const double* x, const double* dx,
                           double alpha_max) const {
  double alpha = alpha_max;
  for (int i = 0; i < l_; ++i) {
    if (dx[i] < 0.0) alpha = std::min(alpha, -x[i] / dx[i]);
  }
  for (size_t c = 0; c < soc_dim_.size(); ++c) {
    const int off = soc_off_[c];
    alpha =
        std::min(alpha, SocStepLength(x + off, dx + off, soc_dim_[c], alpha));
  }
  return std::max(alpha, 0.0);
}

}  // namespace vertiplan::conic
