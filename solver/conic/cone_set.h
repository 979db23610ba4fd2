#pragma once

#include <vector>

#include "solver/conic/problem.h"

namespace vertiplan::conic {

// Kernels of the cone K = R_+^l x Q^{q_1} x ... x Q^{q_N} on vectors of
// length l + sum(q_i): Nesterov-Todd scaling W (W = W' for these cones),
// Jordan algebra, step to the boundary. Init() allocates; every other member
// works in the preallocated workspace.
class ConeSet {
 public:
  void Init(const Cones& cones);

  int rows() const { return rows_; }
  int nonnegative() const { return l_; }
  int num_soc() const { return static_cast<int>(soc_dim_.size()); }
  int soc_offset(int i) const { return soc_off_[i]; }
  int soc_dim(int i) const { return soc_dim_[i]; }
  // Barrier degree: one per orthant coordinate and one per SOC.
  int degree() const { return l_ + num_soc(); }

  // Strict interior test.
  bool IsInterior(const double* x) const;
  // Largest t such that x - t e is still in the (closed) cone: min x_i and
  // t - ||u|| over the blocks. Positive for interior points.
  double Margin(const double* x) const;
  // x += a e (e: identity element: ones for the orthant, (1, 0) per SOC).
  void AddIdentity(double* x, double a) const;
  // Makes x interior: shifts by e so that Margin(x) >= 1 (two stages to avoid
  // cancellation when x is far outside).
  void ShiftToInterior(double* x) const;

  // NT scaling for interior s, z. Returns false when s or z is not interior
  // (the caller stops with a numerical error).
  bool UpdateScaling(const double* s, const double* z);
  // Identity scaling (W = I, lambda undefined): used for the initial point.
  void SetIdentityScaling();

  // y = W x, y = W^-1 x (x, y may not alias).
  void MulW(const double* x, double* y) const;
  void MulWinv(const double* x, double* y) const;
  // Scaled point lambda = W z = W^-1 s.
  const double* lambda() const { return lambda_.data(); }

  // Orthant diagonal of H = W'W, and the NT data of SOC i: H_i = eta^2 (2 w w'
  // - J) with w on the hyperboloid w'Jw = 1.
  double OrthantH(int i) const { return wdiag_[i] * wdiag_[i]; }
  double SocEta(int i) const { return eta_[i]; }
  const double* SocW(int i) const { return wsoc_.data() + soc_off_[i] - l_; }
  // Dense block entry H_i(r, c) of SOC i.
  double SocH(int i, int r, int c) const;
  // Expansion H_i = eta^2 (D + u u' - v v'), D = diag(d, 1, ..., 1),
  // u = (u0, u1 w1), v = (0, v1 w1). Returns false if not representable.
  bool SocExpansion(int i, double* d, double* u0, double* u1, double* v1) const;

  // Jordan product w = x o y.
  void Product(const double* x, const double* y, double* w) const;
  // Solves lambda o w = v for w (inverse Jordan product with lambda).
  void DivideByLambda(const double* v, double* w) const;

  // Largest alpha in [0, alpha_max] with x + alpha dx in the cone (x
  // interior).
  double StepLength(const double* x, const double* dx, double alpha_max) const;

  // Squared Jordan product of lambda minus... w = lambda o lambda.
  void LambdaSquared(double* w) const { Product(lambda(), lambda(), w); }

 private:
  int l_ = 0;
  int rows_ = 0;
  std::vector<int> soc_off_, soc_dim_;
  std::vector<double> wdiag_;  // orthant: sqrt(s/z)
  std::vector<double> wsoc_;   // normalised w per SOC, stacked
  std::vector<double> eta_;
  std::vector<double> lambda_;
};

// Step to the boundary of one SOC (x interior); exposed for unit tests.
double SocStepLength(const double* x, const double* dx, int dim,
                     double alpha_max);

}  // namespace vertiplan::conic
