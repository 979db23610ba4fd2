#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

// Every operation records one node: inlined, or the calls cost more than
// the arithmetic.
#define VERTIPLAN_REV_INLINE [[gnu::always_inline]] inline

namespace vertiplan::ocp {

// Reverse-mode (adjoint) scalar. Rev records every operation on the calling
// thread's RevTape; one backward sweep then gives the gradient of a weighted
// sum of outputs with respect to all inputs at a cost of a few function
// evaluations, whatever the number of inputs (forward mode, Ad1, costs one
// evaluation per input); tangent sweeps over the same tape then give exact
// Hessian columns (second-order adjoint), four per sweep, which is how the
// NLP takes a tapeable point's Hessian (NodeFunctions::WeightedHessian).
//
// A Rev made from a double is a constant (index -1, never on the tape);
// RevTape::Variable makes an input. Sums with a constant keep the operand's
// node (the adjoint passes through unchanged).
struct Rev {
  double v = 0.0;
  int i = -1;        // node on the tape, -1 for a constant
  unsigned gen = 0;  // tape generation the node belongs to
  Rev() = default;
  Rev(double x) : v(x) {}  // NOLINT(google-explicit-constructor): constants
  double value() const { return v; }
};

// The operations of one recording: node k has up to two parents with the
// partial derivatives of k with respect to them. Reused across recordings
// (clear() keeps the capacity), so a warm tape does not allocate.
class RevTape {
 public:
  // Node k = f(node a, node b): first partials da, db and second partials
  // daa, dab, dbb (the second-order adjoint needs them).
  struct Node {
    int a, b;
    double da, db, daa, dab, dbb;
  };

  // Starts a recording on this tape for the calling thread (a tape records
  // one function at a time; recordings do not nest).
  void Begin();
  // Ends it: later operations on Rev are not recorded.
  void End();

  VERTIPLAN_REV_INLINE Rev Variable(double x) {
    Rev r;
    r.v = x;
    r.i = Push(-1, 0.0, -1, 0.0, 0.0, 0.0, 0.0);
    r.gen = generation_;
    return r;
  }
  // adj = d(sum_k seed_k out_k)/d(node), seeded through AddSeed, after
  // Sweep(); read the inputs' through their Rev::i.
  void ClearAdjoints();
  void AddSeed(const Rev& out, double w) {
    if (out.i >= 0 && out.gen == generation_) adj_[out.i] += w;
  }
  void Sweep();
  double adjoint(int node) const { return adj_[node]; }

  // Second-order adjoint after Sweep(), for kLanes tangent directions at
  // once (one pass over the tape for all of them): with the inputs'
  // tangents set by SetTangent (all others zero: ClearTangents first),
  // TangentSweep() gives in second(node, lane) the derivative of
  // adjoint(node) along that lane's tangent, i.e. H t for the inputs (H the
  // Hessian of the seeded sum). Nodes below first_op are inputs (their
  // tangents are not recomputed).
  static constexpr int kLanes = 4;
  void ClearTangents();
  void SetTangent(int node, int lane, double t) {
    tan_[kLanes * node + lane] = t;
  }
  void TangentSweep(int first_op);
  double second(int node, int lane) const {
    return adj2_[kLanes * node + lane];
  }
  int size() const { return size_; }
  int capacity() const { return capacity_; }
  unsigned generation() const { return generation_; }

  // Parents -1 (none) point at node 0, a sink that Begin() puts first:
  // the sweep then needs no branches.
  VERTIPLAN_REV_INLINE int Push(int a, double da, int b, double db, double daa,
                                double dab, double dbb) {
    if (size_ == capacity_) Grow();
    nodes_[size_] = Node{a < 0 ? 0 : a, b < 0 ? 0 : b, da, db, daa, dab, dbb};
    return size_++;
  }

  // The tape the calling thread records on (nullptr outside a recording).
  static RevTape* Active() { return active_; }

 private:
  // Doubles its capacity (amortised: a warm tape never grows again).
  void Grow();

  // A plain buffer: Push is on every operation, and std::vector's
  // push_back was measured not to inline there.
  std::vector<Node> nodes_;
  int size_ = 0, capacity_ = 0;
  std::vector<double> adj_, tan_, adj2_;
  unsigned generation_ = 0;
  // Constant-initialised and defined here, so operations read it without a
  // TLS wrapper call.
  inline static thread_local RevTape* active_ = nullptr;
};

namespace rev_detail {

// r = f(a) with f' = da, f'' = d2.
VERTIPLAN_REV_INLINE Rev Unary(double value, const Rev& a, double da,
                               double d2) {
  Rev r(value);
  if (a.i >= 0) {
    RevTape* t = RevTape::Active();
    r.i = t->Push(a.i, da, -1, 0.0, d2, 0.0, 0.0);
    r.gen = t->generation();
  }
  return r;
}

// r = f(a, b) with partials da, db and second partials daa, dab, dbb.
VERTIPLAN_REV_INLINE Rev Binary(double value, const Rev& a, double da,
                                const Rev& b, double db, double daa, double dab,
                                double dbb) {
  if (a.i < 0) return Unary(value, b, db, dbb);
  if (b.i < 0) return Unary(value, a, da, daa);
  Rev r(value);
  RevTape* t = RevTape::Active();
  r.i = t->Push(a.i, da, b.i, db, daa, dab, dbb);
  r.gen = t->generation();
  return r;
}

// Same value and the same node of the same recording: the SharedLoads-style
// caches compare inputs with this.
VERTIPLAN_REV_INLINE bool Same(const Rev& a, const Rev& b) {
  return a.v == b.v && a.i == b.i && (a.i < 0 || a.gen == b.gen);
}

}  // namespace rev_detail

VERTIPLAN_REV_INLINE Rev operator+(const Rev& a, const Rev& b) {
  return rev_detail::Binary(a.v + b.v, a, 1.0, b, 1.0, 0.0, 0.0, 0.0);
}
VERTIPLAN_REV_INLINE Rev operator-(const Rev& a, const Rev& b) {
  return rev_detail::Binary(a.v - b.v, a, 1.0, b, -1.0, 0.0, 0.0, 0.0);
}
VERTIPLAN_REV_INLINE Rev operator*(const Rev& a, const Rev& b) {
  return rev_detail::Binary(a.v * b.v, a, b.v, b, a.v, 0.0, 1.0, 0.0);
}
VERTIPLAN_REV_INLINE Rev operator/(const Rev& a, const Rev& b) {
  const double ib = 1.0 / b.v;
  const double r = a.v * ib;
  return rev_detail::Binary(a.v / b.v, a, ib, b, -r * ib, 0.0, -ib * ib,
                            2.0 * r * ib * ib);
}
VERTIPLAN_REV_INLINE Rev operator-(const Rev& a) {
  return rev_detail::Unary(-a.v, a, -1.0, 0.0);
}
VERTIPLAN_REV_INLINE Rev operator+(const Rev& a, double k) {
  Rev r = a;
  r.v += k;
  return r;
}
VERTIPLAN_REV_INLINE Rev operator+(double k, const Rev& a) { return a + k; }
VERTIPLAN_REV_INLINE Rev operator-(const Rev& a, double k) {
  Rev r = a;
  r.v -= k;
  return r;
}
VERTIPLAN_REV_INLINE Rev operator-(double k, const Rev& a) {
  return rev_detail::Unary(k - a.v, a, -1.0, 0.0);
}
VERTIPLAN_REV_INLINE Rev operator*(const Rev& a, double k) {
  return rev_detail::Unary(a.v * k, a, k, 0.0);
}
VERTIPLAN_REV_INLINE Rev operator*(double k, const Rev& a) { return a * k; }
VERTIPLAN_REV_INLINE Rev operator/(const Rev& a, double k) {
  return rev_detail::Unary(a.v / k, a, 1.0 / k, 0.0);
}
VERTIPLAN_REV_INLINE Rev operator/(double k, const Rev& a) {
  const double ia = 1.0 / a.v;
  const double r = k / a.v;
  return rev_detail::Unary(r, a, -r * ia, 2.0 * r * ia * ia);
}
VERTIPLAN_REV_INLINE Rev& operator+=(Rev& a, const Rev& b) { return a = a + b; }
VERTIPLAN_REV_INLINE Rev& operator-=(Rev& a, const Rev& b) { return a = a - b; }
VERTIPLAN_REV_INLINE Rev& operator*=(Rev& a, const Rev& b) { return a = a * b; }
VERTIPLAN_REV_INLINE Rev& operator/=(Rev& a, const Rev& b) { return a = a / b; }

VERTIPLAN_REV_INLINE Rev sqrt(const Rev& a) {
  const double s = std::sqrt(a.v);
  const double d = 0.5 / s;
  return rev_detail::Unary(s, a, d, -0.5 * d / a.v);
}
VERTIPLAN_REV_INLINE Rev sin(const Rev& a) {
  const double sv = std::sin(a.v);
  return rev_detail::Unary(sv, a, std::cos(a.v), -sv);
}
VERTIPLAN_REV_INLINE Rev cos(const Rev& a) {
  const double cv = std::cos(a.v);
  return rev_detail::Unary(cv, a, -std::sin(a.v), -cv);
}
VERTIPLAN_REV_INLINE Rev exp(const Rev& a) {
  const double e = std::exp(a.v);
  return rev_detail::Unary(e, a, e, e);
}
VERTIPLAN_REV_INLINE Rev atan2(const Rev& a, const Rev& b) {
  const double h = a.v * a.v + b.v * b.v;
  const double h2 = h * h;
  return rev_detail::Binary(std::atan2(a.v, b.v), a, b.v / h, b, -a.v / h,
                            -2.0 * a.v * b.v / h2, (a.v * a.v - b.v * b.v) / h2,
                            2.0 * a.v * b.v / h2);
}

using RevVector = Eigen::Matrix<Rev, Eigen::Dynamic, 1>;

}  // namespace vertiplan::ocp

namespace Eigen {
// Storage and element access only: no Eigen arithmetic runs on Rev.
template <>
struct NumTraits<vertiplan::ocp::Rev> : NumTraits<double> {
  using Real = vertiplan::ocp::Rev;
  using NonInteger = vertiplan::ocp::Rev;
  using Nested = vertiplan::ocp::Rev;
  using Literal = double;
  enum {
    IsComplex = 0,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 3,
    MulCost = 3
  };
};
}  // namespace Eigen
