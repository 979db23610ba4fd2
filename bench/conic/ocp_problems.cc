#include "bench/conic/ocp_problems.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/SVD>

namespace vertiplan::conic::bench {

Problem MakeOcpSocp(const OcpSpec& spec) {
  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  const int N = spec.nodes, nx = spec.nx, nu = spec.nu;
  const double dt = 0.1;
  // Banded dynamics: lightly damped chain.
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(nx, nx);
  for (int i = 0; i < nx; ++i) {
    A(i, i) += -0.05 * dt * u(rng);
    if (i + 1 < nx) {
      A(i, i + 1) = dt * g(rng);
      A(i + 1, i) = dt * g(rng);
    }
  }
  // Non-expansive (||A||_2 <= 1) so the uncontrolled trajectory stays bounded.
  const double anorm =
      Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues()(0);
  if (anorm > 1.0) A /= anorm;
  Eigen::MatrixXd B(nx, nu);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < nu; ++j) B(i, j) = dt * g(rng);
  }
  Eigen::VectorXd c(nx);
  for (int i = 0; i < nx; ++i) c[i] = 0.01 * g(rng);
  Eigen::VectorXd x0(nx);
  for (int i = 0; i < nx; ++i) x0[i] = 3.0 * g(rng);
  // Variable offsets (stage-wise).
  std::vector<int> xo(N), uo(N - 1);
  int n = 0;
  for (int k = 0; k < N; ++k) {
    xo[k] = n;
    n += nx;
    if (k < N - 1) {
      uo[k] = n;
      n += nu;
    }
  }
  Problem pr;
  pr.q = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::Triplet<double, int>> tp, ta, tg;
  // Bounds |x_{k,i}| <= x_max on the first half of the states, with x_max
  // from the uncontrolled trajectory (u = 0 is feasible), so only the
  // tracking cost (reference beyond x_max) makes them active.
  const int nb = std::max(1, nx / 2);
  double xmax = 1.0;
  {
    Eigen::VectorXd xs = x0;
    for (int k = 1; k < N; ++k) {
      xs = A * xs + c;
      xmax = std::max(xmax, 1.05 * xs.head(nb).cwiseAbs().maxCoeff());
    }
  }
  // Cost: sum (x - r)'Q(x - r) + u'R u, reference r_k a slow sinusoid.
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < nx; ++i) {
      const double qd = (k == N - 1 ? 10.0 : 1.0) * u(rng);
      const double r = (i < nb ? 1.5 * xmax : 1.0) * std::sin(0.05 * k + i);
      tp.emplace_back(xo[k] + i, xo[k] + i, qd);
      pr.q[xo[k] + i] = -qd * r;
    }
    if (k < N - 1) {
      for (int j = 0; j < nu; ++j) tp.emplace_back(uo[k] + j, uo[k] + j, 0.1 * u(rng));
    }
  }
  // Equalities: x_0 = x0; x_{k+1} - A x_k - B u_k = c.
  std::vector<double> b;
  int row = 0;
  for (int i = 0; i < nx; ++i) {
    ta.emplace_back(row++, xo[0] + i, 1.0);
    b.push_back(x0[i]);
  }
  for (int k = 0; k + 1 < N; ++k) {
    for (int i = 0; i < nx; ++i) {
      ta.emplace_back(row, xo[k + 1] + i, 1.0);
      for (int j = 0; j < nx; ++j) {
        if (A(i, j) != 0.0) ta.emplace_back(row, xo[k] + j, -A(i, j));
      }
      for (int j = 0; j < nu; ++j) ta.emplace_back(row, uo[k] + j, -B(i, j));
      b.push_back(c[i]);
      ++row;
    }
  }
  const int p = row;
  std::vector<double> h;
  int grow = 0;
  for (int k = 1; k < N; ++k) {
    for (int i = 0; i < nb; ++i) {
      tg.emplace_back(grow++, xo[k] + i, 1.0);
      h.push_back(xmax);
      tg.emplace_back(grow++, xo[k] + i, -1.0);
      h.push_back(xmax);
    }
  }
  pr.cones.nonnegative = grow;
  // One SOC per stage: (u_max, u_k) in Q^{nu+1}.
  const double umax = 1.0;
  for (int k = 0; k + 1 < N; ++k) {
    h.push_back(umax);
    ++grow;
    for (int j = 0; j < nu; ++j) {
      tg.emplace_back(grow++, uo[k] + j, -1.0);
      h.push_back(0.0);
    }
    pr.cones.soc.push_back(nu + 1);
  }
  pr.P.resize(n, n);
  pr.P.setFromTriplets(tp.begin(), tp.end());
  pr.A.resize(p, n);
  pr.A.setFromTriplets(ta.begin(), ta.end());
  pr.b = Eigen::Map<Eigen::VectorXd>(b.data(), p);
  pr.G.resize(grow, n);
  pr.G.setFromTriplets(tg.begin(), tg.end());
  pr.h = Eigen::Map<Eigen::VectorXd>(h.data(), grow);
  pr.P.makeCompressed();
  pr.A.makeCompressed();
  pr.G.makeCompressed();
  return pr;
}

}  // namespace vertiplan::conic::bench
