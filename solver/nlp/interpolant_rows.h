#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "solver/transcription/collocation.h"
#include "solver/transcription/collocation_problem.h"

namespace vertiplan::nlp {

// Rows that keep Hermite-Simpson's interpolants inside the box bounds on the
// whole interval, not only at its three points (Bernstein polynomials lie in
// the convex hull of their coefficients). Sufficient, not necessary: they
// also forbid an interpolant that touches a bound strictly inside an
// interval. Without them the interpolants may leave the bounds between the
// points (the quadratic control by up to 1/8 of the bounds' range).
// - Controls: the quadratic through u_a, u_m, u_b (s = 0, 1/2, 1) has the
//   Bernstein coefficients u_a, 2 u_m - (u_a + u_b) / 2, u_b: one linear row
//   per interval and bounded control.
// - Integrator states (x_i' = u_j, e.g. an actuator position driven by its
//   rate): x_i is the cubic Hermite with end slopes h u_a, h u_b (and the
//   exact integral of the quadratic control), Bernstein coefficients x_a,
//   x_a + h u_a / 3, x_b - h u_b / 3, x_b with h = duration * fraction: two
//   bilinear rows per interval and bounded state.
struct InterpolantRows {
  enum class Kind { kControl, kIntegrator };
  // Per row. kControl: g = 2 v[m] - (v[a] + v[b]) / 2. kIntegrator:
  // g = v[a] + coef * v[m] * v[b] with a = the state, m = the duration,
  // b = the control (coef = +-fraction / 3).
  std::vector<Kind> kind;
  std::vector<int> var_a, var_m, var_b, phase, interval;
  std::vector<double> coef, lower, upper, scale;
  int size() const { return static_cast<int>(var_a.size()); }

  // Rows for every interval of every phase: each control with a finite bound
  // (if controls) and each pair (state, control) of `integrators` whose
  // state has a finite bound; none for other schemes than Hermite-Simpson.
  static InterpolantRows Build(
      const transcription::CollocationProblem& problem,
      const transcription::Collocation& nlp, bool controls,
      const std::vector<std::pair<int, int>>& integrators);
  // "" or why the rows cannot be used with `nlp` (an integrator row's
  // Hessian entry missing from the collocation's pattern). Sets the
  // positions HessianValues adds to.
  std::string Bind(const transcription::Collocation& nlp);

  void Evaluate(const double* v, double* g) const;
  // Jacobian: 3 entries per row, rows numbered from row0.
  void Structure(int row0, int* rows, int* cols) const;
  void Values(const double* v, double* values) const;
  // Adds sum_r lambda_r d2 g_r / dv2 into the collocation's Hessian values
  // (its lower-triangle pattern; Bind first).
  void AddHessian(const double* lambda, double* values) const;

 private:
  std::vector<int> hess_pos_;  // per row; -1 for linear rows
};

// Multipliers of `from`'s rows carried onto `to`'s (another mesh of the same
// problem, rows built alike): each new interval takes the multipliers of the
// old interval that contains its middle, scaled by the ratio of the widths (a
// density, as the path rows in TransferDuals). False and nothing written on
// a mismatch.
bool TransferInterpolantDuals(const transcription::Collocation& from_nlp,
                              const InterpolantRows& from,
                              const Eigen::VectorXd& lambda,
                              const transcription::Collocation& to_nlp,
                              const InterpolantRows& to,
                              Eigen::VectorXd& lambda_out);

}  // namespace vertiplan::nlp
