#pragma once

// Small optimal-control problems with known optima, for the NLP tests.

#include <cmath>
#include <limits>
#include <memory>

#include "solver/nlp/solver.h"
#include "solver/transcription/collocation_problem.h"

namespace vertiplan::nlp::testing {

constexpr double kInf = std::numeric_limits<double>::infinity();

// x = [p, v], u = [a]: p' = v, v' = a, L = a^2.
struct DoubleIntegrator {
  template <class S>
  void operator()(const Eigen::Matrix<S, -1, 1>& z,
                  Eigen::Matrix<S, -1, 1>& out) const {
    out.resize(3);
    out[0] = z[1];
    out[1] = z[2];
    out[2] = z[2] * z[2];
  }
};

inline transcription::CollocationPhase DoubleIntegratorPhase(double dmin,
                                                             double dmax) {
  transcription::CollocationPhase ph;
  ph.functions =
      std::make_shared<transcription::NodeFunctionsOf<DoubleIntegrator>>(
          DoubleIntegrator{}, 2, 1, 0);
  ph.x_lower = Eigen::Vector2d(-kInf, -kInf);
  ph.x_upper = Eigen::Vector2d(kInf, kInf);
  ph.u_lower = Eigen::VectorXd::Constant(1, -kInf);
  ph.u_upper = Eigen::VectorXd::Constant(1, kInf);
  ph.g_lower.resize(0);
  ph.g_upper.resize(0);
  ph.x0_lower = ph.x0_upper = ph.xf_lower = ph.xf_upper =
      Eigen::Vector2d::Zero();
  ph.x0_lower = ph.x_lower;
  ph.x0_upper = ph.x_upper;
  ph.xf_lower = ph.x_lower;
  ph.xf_upper = ph.x_upper;
  ph.duration_lower = dmin;
  ph.duration_upper = dmax;
  return ph;
}

// Rest-to-rest p: 0 -> 1 in total time 1 split into `phases` phases with free
// durations: the optimum is u = 6 - 12 t, J = 12 whatever the split.
inline transcription::CollocationProblem RestToRest(int phases) {
  transcription::CollocationProblem pr;
  for (int p = 0; p < phases; ++p) {
    pr.phases.push_back(phases == 1 ? DoubleIntegratorPhase(1.0, 1.0)
                                    : DoubleIntegratorPhase(0.1, 0.9));
  }
  pr.phases.front().x0_lower = pr.phases.front().x0_upper =
      Eigen::Vector2d(0.0, 0.0);
  pr.phases.back().xf_lower = pr.phases.back().xf_upper =
      Eigen::Vector2d(1.0, 0.0);
  if (phases > 1) {
    pr.duration_rows.push_back({std::vector<double>(phases, 1.0), 1.0, 1.0});
    pr.LinkAllStates();
  }
  return pr;
}

// Brachistochrone, y positive down: x' = v sin(th), y' = v cos(th), v' = g
// cos(th).
struct Brachistochrone {
  double g = 9.81;
  template <class S>
  void operator()(const Eigen::Matrix<S, -1, 1>& z,
                  Eigen::Matrix<S, -1, 1>& out) const {
    using std::cos;
    using std::sin;
    out.resize(4);
    out[0] = z[2] * sin(z[3]);
    out[1] = z[2] * cos(z[3]);
    out[2] = g * cos(z[3]);
    out[3] = S(0.0);
  }
};

struct FinalTime {
  template <class S>
  S operator()(const Eigen::Matrix<S, -1, 1>& e) const {
    return e[e.size() - 1];
  }
};

// Straight-line start for BrachistochroneProblem(X, Y): one unit of time,
// (x, y, v) = (X, Y, 4) t, u = 1.
inline InitialGuess BrachistochroneGuess(double X = 2.0, double Y = 1.0) {
  InitialGuess g;
  g.durations = {1.0};
  g.function = [X, Y](int, double t, Eigen::Ref<Eigen::VectorXd> x,
                      Eigen::Ref<Eigen::VectorXd> u) {
    x << X * t, Y * t, 4.0 * t;
    u << 1.0;
  };
  return g;
}

inline transcription::CollocationProblem BrachistochroneProblem(double X,
                                                                double Y) {
  transcription::CollocationPhase ph;
  ph.functions =
      std::make_shared<transcription::NodeFunctionsOf<Brachistochrone>>(
          Brachistochrone{}, 3, 1, 0);
  ph.mayer = std::make_shared<transcription::EndpointFunctionOf<FinalTime>>(
      FinalTime{}, 3);
  ph.x_lower = Eigen::Vector3d(0.0, 0.0, 0.0);
  ph.x_upper = Eigen::Vector3d(10.0, 10.0, 20.0);
  ph.u_lower = Eigen::VectorXd::Constant(1, 0.0);
  ph.u_upper = Eigen::VectorXd::Constant(1, M_PI);
  ph.g_lower.resize(0);
  ph.g_upper.resize(0);
  ph.x0_lower = ph.x0_upper = Eigen::Vector3d::Zero();
  ph.xf_lower = Eigen::Vector3d(X, Y, 0.0);
  ph.xf_upper = Eigen::Vector3d(X, Y, 20.0);
  ph.duration_lower = 0.1;
  ph.duration_upper = 5.0;
  transcription::CollocationProblem pr;
  pr.phases.push_back(ph);
  return pr;
}

// Cycloid through the origin and (X, Y): time of descent.
inline double BrachistochroneTime(double X, double Y, double g) {
  double lo = 1e-6, hi = 2 * M_PI - 1e-6;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (lo + hi);
    ((m - std::sin(m)) / (1 - std::cos(m)) < X / Y ? lo : hi) = m;
  }
  const double phi = 0.5 * (lo + hi);
  const double r = Y / (1 - std::cos(phi));
  return phi * std::sqrt(r / g);
}

// A deliberately nonlinear problem for derivative checks: every output depends
// on several inputs, and there are path constraints and a Mayer term.
struct Contrived {
  template <class S>
  void operator()(const Eigen::Matrix<S, -1, 1>& z,
                  Eigen::Matrix<S, -1, 1>& out) const {
    using std::cos;
    using std::exp;
    using std::sin;
    using std::sqrt;
    out.resize(3 + 1 + 2);
    out[0] = z[1] * sin(z[3]) + z[0] * z[0];
    out[1] = cos(z[0] * z[1]) + z[3] * z[4];
    out[2] = -0.5 * z[2] * z[2] * z[2] + z[4];
    out[3] = exp(0.1 * z[0]) * z[3] * z[3] + z[4] * z[4] * z[1];
    out[4] = z[0] * z[0] + z[1] * z[1];
    out[5] = sqrt(1.0 + z[3] * z[3]) * z[2];
  }
};

struct ContrivedMayer {
  template <class S>
  S operator()(const Eigen::Matrix<S, -1, 1>& e) const {
    using std::sin;
    return e[0] * e[4] + sin(e[6]) * e[1] * e[1] + e[5] * e[6];
  }
};

inline transcription::CollocationProblem ContrivedProblem() {
  transcription::CollocationProblem pr;
  for (int p = 0; p < 2; ++p) {
    transcription::CollocationPhase ph;
    ph.functions = std::make_shared<transcription::NodeFunctionsOf<Contrived>>(
        Contrived{}, 3, 2, 2);
    if (p == 1) {
      ph.mayer =
          std::make_shared<transcription::EndpointFunctionOf<ContrivedMayer>>(
              ContrivedMayer{}, 3);
    }
    ph.x_lower = ph.x0_lower = ph.xf_lower = Eigen::Vector3d::Constant(-kInf);
    ph.x_upper = ph.x0_upper = ph.xf_upper = Eigen::Vector3d::Constant(kInf);
    ph.u_lower = Eigen::Vector2d::Constant(-kInf);
    ph.u_upper = Eigen::Vector2d::Constant(kInf);
    ph.g_lower = Eigen::Vector2d::Constant(-kInf);
    ph.g_upper = Eigen::Vector2d::Constant(4.0);
    ph.duration_lower = 0.5;
    ph.duration_upper = 2.0;
    pr.phases.push_back(ph);
  }
  pr.duration_rows.push_back({{1.0, 1.0}, 2.0, 2.0});
  pr.LinkAllStates();
  return pr;
}

}  // namespace vertiplan::nlp::testing
