#include "solver/models/tiltwing.h"

#include <atomic>

namespace vertiplan::models {

TiltwingModel::TiltwingModel(const TiltwingParameters& params)
    : params_(params) {
  static std::atomic<std::uint64_t> next_id{1};
  id_ = next_id.fetch_add(1);
  inertia_ << params.ixx, 0.0, -params.ixz, 0.0, params.iyy, 0.0, -params.ixz,
      0.0, params.izz;
  inv_inertia_ = inertia_.inverse();
}

std::vector<std::string> TiltwingModel::state_names() const {
  return {"u",     "v",   "w",       "p",       "q",      "r",   "phi",
          "theta", "psi", "X",       "Y",       "Z",      "w12", "w34",
          "w56",   "w78", "delta_w", "delta_a", "delta_e"};
}

std::vector<std::string> TiltwingModel::control_names() const {
  return {"w12_rate",     "w34_rate",     "w56_rate",    "w78_rate",
          "delta_w_rate", "delta_a_rate", "delta_e_rate"};
}

void TiltwingModel::JacobianPattern(Eigen::Ref<Eigen::MatrixXi> A,
                                    Eigen::Ref<Eigen::MatrixXi> B) const {
  A.setZero();
  B.setZero();
  // Forces and moments: body velocity, rates, attitude (gravity), actuators.
  for (int r = kU; r <= kR; ++r) {
    for (int c = kU; c <= kTheta; ++c) A(r, c) = 1;
    for (int c = kActuator0; c < kNumTiltwingStates; ++c) A(r, c) = 1;
  }
  // Rates enter the moments only (spin-up, gyroscopic, motor torque).
  for (int r = kP; r <= kR; ++r) {
    for (int c = 0; c < kNumActuators; ++c) B(r, c) = 1;
  }
  for (int r = kPhi; r <= kPsi; ++r) {
    for (int c = kP; c <= kTheta; ++c) A(r, c) = 1;
  }
  for (int r = kX; r <= kZ; ++r) {
    for (int c : {kU, kV, kW, kPhi, kTheta, kPsi}) A(r, c) = 1;
  }
  for (int i = 0; i < kNumActuators; ++i) B(kActuator0 + i, i) = 1;
}

}  // namespace vertiplan::models
