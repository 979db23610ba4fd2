#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "solver/ocp/autodiff.h"
#include "solver/ocp/multi_phase_problem.h"

namespace {

using namespace vertiplan::ocp;

// xdot = 0 with n states and one control: only its size matters here.
class Sized final : public DynamicsModel {
 public:
  explicit Sized(int n) : n_(n) {}
  std::string_view name() const override { return "sized"; }
  int num_states() const override { return n_; }
  int num_controls() const override { return 1; }
  std::vector<std::string> state_names() const override {
    return std::vector<std::string>(n_, "x");
  }
  std::vector<std::string> control_names() const override { return {"u"}; }
  void Evaluate(ConstVectorRef, ConstVectorRef, ConstVectorRef,
                VectorRef xdot) const override {
    xdot.setZero();
  }
  void Evaluate(const Ad1Vector&, const Ad1Vector&, const Ad1Vector&,
                Ad1Vector& xdot) const override {
    for (auto& v : xdot) v = Ad1(0.0);
  }
  void Evaluate(const Ad2Vector&, const Ad2Vector&, const Ad2Vector&,
                Ad2Vector& xdot) const override {
    for (auto& v : xdot) v = Ad2(0.0);
  }

 private:
  int n_;
};

std::string ValidateWith(int nx) {
  MultiPhaseProblem problem;
  Phase ph;
  ph.model = std::make_shared<Sized>(nx);
  problem.phases.push_back(ph);
  return problem.Validate();
}

TEST(ProblemCapacity, ModelTooLargeForTheDerivativeScalarsIsRefused) {
  // 2 nx + 1 = 49 > 48: a Mayer term could not be differentiated.
  const std::string too_big = ValidateWith(24);
  EXPECT_NE(too_big.find("phases[0].model"), std::string::npos) << too_big;
  EXPECT_NE(too_big.find("derivative capacity"), std::string::npos) << too_big;
  // 2 nx + 1 = 47 fits; whatever else is missing, it is not the capacity.
  const std::string fits = ValidateWith(23);
  EXPECT_EQ(fits.find("derivative capacity"), std::string::npos) << fits;
  EXPECT_FALSE(fits.empty());  // the blank phase has no duration
}

}  // namespace
