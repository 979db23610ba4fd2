#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace vertiplan::transcription {

enum class CollocationScheme { kTrapezoidal, kHermiteSimpson };

std::string ToString(CollocationScheme scheme);

// A block of nx defect rows on one interval of width h (in phase time):
//   sum_j linear[j].second * x(point linear[j].first)
//     + h * sum_j dynamics[j].second * f(point dynamics[j].first) = 0
// Points are counted from the interval's first grid point.
struct DefectBlock {
  std::vector<std::pair<int, double>> linear;
  std::vector<std::pair<int, double>> dynamics;
};

// What a scheme puts on one interval. Consecutive intervals share their end
// point.
struct SchemeStencil {
  int points_per_interval = 1;  // new grid points per interval
  std::vector<double>
      point_position;  // in [0, 1], for points 0..points_per_interval
  std::vector<DefectBlock> blocks;
  std::vector<std::pair<int, double>>
      quadrature;  // weight times h on each point
  int order = 2;   // global order of accuracy of the states
};

const SchemeStencil& StencilFor(CollocationScheme scheme);

// State and control inside one interval at s in [0, 1], from the interval's
// grid values (columns = points 0..points_per_interval) and the dynamics there.
void InterpolateInterval(CollocationScheme scheme, double h, double s,
                         const Eigen::MatrixXd& x, const Eigen::MatrixXd& f,
                         const Eigen::MatrixXd& u,
                         Eigen::Ref<Eigen::VectorXd> x_out,
                         Eigen::Ref<Eigen::VectorXd> u_out);

}  // namespace vertiplan::transcription
