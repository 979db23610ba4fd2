// The reverse-mode tape (ocp::Rev): gradients and second-order adjoints
// against nested forward AD (Ad2) on a function that uses every operation,
// and the tape's bookkeeping (constants, generations, reuse).
#include "solver/ocp/reverse_ad.h"

#include <gtest/gtest.h>

#include <cmath>

#include "solver/ocp/autodiff.h"

namespace vertiplan::ocp {
namespace {

using std::atan2;
using std::cos;
using std::exp;
using std::sin;
using std::sqrt;

// Two outputs of three inputs through every operation Rev has, with
// constants mixed in and a node used twice (x * x).
template <class S>
void Function(const S* z, S* out) {
  const S& x = z[0];
  const S& y = z[1];
  const S& t = z[2];
  S a = x * y + 2.0 * x - y / 3.0 + 1.5;
  S b = (x - 0.5) / (y + 4.0) - 3.0 / (t * t + 1.0) + (2.0 - t);
  S c = sqrt(x * x + y * y + 0.3) * exp(0.2 * t) + sin(x * t) * cos(y);
  S d = atan2(y + 0.1, x - 2.0) * (-t) + 0.25 - x / 2.0;
  a += b;
  a -= 0.5 * c;
  a *= d;
  b /= c + 2.0;
  out[0] = a;
  out[1] = b + (1.0 + c) * 0.5;
}

// Gradient and Hessian of w' out by nested forward AD.
void Reference(const double* z, const double* w, double* g, double* h) {
  Ad2 za[3], out[2];
  for (int a = 0; a < 3; ++a) {
    Ad1Vector outer(3);
    for (int b = 0; b < 3; ++b)
      outer[b] = Ad1(a == b ? 1.0 : 0.0, Eigen::VectorXd::Zero(3));
    za[a] = Ad2(Ad1(z[a], 3, a), outer);
  }
  Function(za, out);
  for (int a = 0; a < 3; ++a) {
    g[a] = 0.0;
    for (int b = 0; b < 3; ++b) h[3 * a + b] = 0.0;
    for (int k = 0; k < 2; ++k) {
      g[a] += w[k] * out[k].value().derivatives()[a];
      for (int b = 0; b < 3; ++b)
        h[3 * a + b] += w[k] * out[k].derivatives()[a].derivatives()[b];
    }
  }
}

TEST(ReverseAd, GradientAndSecondOrderAdjointMatchNestedForwardAd) {
  const double z[3] = {0.7, -1.3, 0.4};
  const double w[2] = {0.8, -2.5};
  double g_ref[3], h_ref[9];
  Reference(z, w, g_ref, h_ref);

  RevTape tape;
  tape.Begin();
  Rev zr[3], out[2];
  for (int a = 0; a < 3; ++a) zr[a] = tape.Variable(z[a]);
  Function(zr, out);
  tape.End();
  double values[2];
  Function(z, values);
  EXPECT_EQ(out[0].value(), values[0]);
  EXPECT_EQ(out[1].value(), values[1]);
  tape.ClearAdjoints();
  for (int k = 0; k < 2; ++k) tape.AddSeed(out[k], w[k]);
  tape.Sweep();
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(tape.adjoint(zr[a].i), g_ref[a], 1e-13 * std::abs(g_ref[a]))
        << a;
  }
  // One column per lane; then the three columns again in other lanes, with
  // a combined direction in the last: lanes are independent and linear.
  tape.ClearTangents();
  for (int c = 0; c < 3; ++c) tape.SetTangent(zr[c].i, c, 1.0);
  tape.TangentSweep(zr[2].i + 1);
  for (int c = 0; c < 3; ++c) {
    for (int b = 0; b < 3; ++b) {
      const double ref = h_ref[3 * b + c];
      EXPECT_NEAR(tape.second(zr[b].i, c), ref, 1e-12 * (1.0 + std::abs(ref)))
          << b << "," << c;
    }
  }
  static_assert(RevTape::kLanes == 4);
  tape.ClearTangents();
  for (int c = 0; c < 3; ++c) {
    tape.SetTangent(zr[c].i, c + 1, 1.0);
    tape.SetTangent(zr[c].i, 0, 0.5 * (c + 1));
  }
  tape.TangentSweep(zr[2].i + 1);
  for (int b = 0; b < 3; ++b) {
    double combined = 0.0;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(tape.second(zr[b].i, c + 1), h_ref[3 * b + c],
                  1e-12 * (1.0 + std::abs(h_ref[3 * b + c])));
      combined += 0.5 * (c + 1) * h_ref[3 * b + c];
    }
    EXPECT_NEAR(tape.second(zr[b].i, 0), combined,
                1e-12 * (1.0 + std::abs(combined)));
  }
  // The gradient is not trivially zero (the test would pass on nothing).
  EXPECT_GT(std::abs(g_ref[0]) + std::abs(g_ref[1]) + std::abs(g_ref[2]), 0.1);
}

TEST(ReverseAd, ConstantsStayOffTheTapeAndSumsWithConstantsShareTheNode) {
  RevTape tape;
  tape.Begin();
  const int empty = tape.size();
  const Rev k = Rev(2.0) * Rev(3.0) + 1.0;
  EXPECT_EQ(k.i, -1);
  EXPECT_EQ(k.value(), 7.0);
  EXPECT_EQ(tape.size(), empty);
  const Rev x = tape.Variable(1.5);
  const Rev y = x + 4.0;
  EXPECT_EQ(y.i, x.i);
  EXPECT_EQ(y.value(), 5.5);
  const Rev z = x * k;  // one parent: the constant is folded in
  EXPECT_EQ(tape.size(), empty + 2);
  tape.End();
  tape.ClearAdjoints();
  tape.AddSeed(z, 1.0);
  tape.AddSeed(k, 100.0);  // a constant output seeds nothing
  tape.Sweep();
  EXPECT_EQ(tape.adjoint(x.i), 7.0);
}

TEST(ReverseAd, GenerationsSeparateRecordingsAndAWarmTapeDoesNotGrow) {
  RevTape tape;
  tape.Begin();
  const Rev x1 = tape.Variable(1.0);
  Rev s = x1;
  for (int i = 0; i < 10000; ++i) s = s * 1.0001 + x1;  // past the first block
  const int size = tape.size();
  EXPECT_GT(size, 10000);
  tape.End();
  tape.Begin();
  const Rev x2 = tape.Variable(1.0);
  // Same value and node index, another recording: not the same input.
  EXPECT_EQ(x2.i, x1.i);
  EXPECT_FALSE(rev_detail::Same(x1, x2));
  EXPECT_TRUE(rev_detail::Same(x2, x2));
  EXPECT_TRUE(rev_detail::Same(Rev(3.0), Rev(3.0)));
  const int capacity = tape.capacity();
  Rev t = x2;
  for (int i = 0; i < 10000; ++i) t = t * 1.0001 + x2;
  EXPECT_EQ(tape.size(), size);
  EXPECT_EQ(tape.capacity(), capacity);  // no new storage
  tape.End();
  EXPECT_EQ(RevTape::Active(), nullptr);
}

}  // namespace
}  // namespace vertiplan::ocp
