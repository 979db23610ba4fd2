#include "solver/models/ehang184.h"

#include <cmath>
#include <sstream>

namespace vertiplan::models {
namespace {

std::string Positive(const char* field, double v) {
  if (std::isfinite(v) && v > 0.0) return "";
  std::ostringstream os;
  os << field << " = " << v << ": must be finite and > 0";
  return os.str();
}

}  // namespace

std::string Ehang184Parameters::Validate() const {
  for (auto [f, v] : {std::pair{"mass_kg", mass_kg},
                      {"front_area_m2", front_area_m2},
                      {"top_area_m2", top_area_m2},
                      {"drag_coefficient", drag_coefficient},
                      {"air_density_kgpm3", air_density_kgpm3},
                      {"gravity_mps2", gravity_mps2}}) {
    if (auto s = Positive(f, v); !s.empty()) return s;
  }
  return "";
}

Ehang184::Ehang184(const Ehang184Parameters& params, bool with_u3)
    : params_(params),
      with_u3_(with_u3),
      inv_mass_(1.0 / params.mass_kg),
      kx_(0.5 * params.air_density_kgpm3 * params.drag_coefficient *
          params.front_area_m2),
      kz_(0.5 * params.air_density_kgpm3 * params.drag_coefficient *
          params.top_area_m2) {}

std::vector<std::string> Ehang184::state_names() const {
  return {"x", "z", "Vx", "Vz"};
}

std::vector<std::string> Ehang184::control_names() const {
  if (with_u3_) return {"u1", "u2", "u3"};
  return {"u1", "u2"};
}

void Ehang184::Linearize(ocp::ConstVectorRef x, ocp::ConstVectorRef u,
                         ocp::ConstVectorRef p, ocp::VectorRef f,
                         ocp::MatrixRef A, ocp::MatrixRef B) const {
  Dynamics<double>(x, u, p, f);
  // Fixed-size blocks: a plain setZero() of a dynamic Ref is a generic loop
  // that cost more than the rest of this function (the FOH calls it 64 times
  // per interval).
  A.topLeftCorner<4, 4>().setZero();
  if (with_u3_) {
    B.topLeftCorner<4, 3>().setZero();
  } else {
    B.topLeftCorner<4, 2>().setZero();
  }
  A(0, 2) = 1.0;
  A(1, 3) = 1.0;
  const bool paper = params_.drag_law == DragLaw::kPaper;
  // d(V^2)/dV = 2V; d(V|V|)/dV = 2|V|.
  const double dvx = paper ? 2.0 * x[2] : 2.0 * std::abs(x[2]);
  const double dvz = paper ? 2.0 * x[3] : 2.0 * std::abs(x[3]);
  A(2, 2) = -kx_ * dvx * inv_mass_;
  A(3, 3) = -kz_ * dvz * inv_mass_;
  B(2, 0) = inv_mass_;
  B(3, 1) = inv_mass_;
}

void Ehang184::JacobianPattern(Eigen::Ref<Eigen::MatrixXi> A,
                               Eigen::Ref<Eigen::MatrixXi> B) const {
  A.setZero();
  B.setZero();
  A(0, 2) = A(1, 3) = A(2, 2) = A(3, 3) = 1;
  B(2, 0) = B(3, 1) = 1;
}

}  // namespace vertiplan::models
