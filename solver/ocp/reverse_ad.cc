#include "solver/ocp/reverse_ad.h"

namespace vertiplan::ocp {

namespace {
// Generations are per thread (the caches that compare them are too), so two
// tapes on one thread never share one.
thread_local unsigned next_generation = 0;
}  // namespace

void RevTape::Begin() {
  size_ = 0;
  // A new generation: nodes of earlier recordings (in caches keyed on Rev
  // inputs) never match the new ones.
  if (++next_generation == 0) ++next_generation;
  generation_ = next_generation;
  Push(-1, 0.0, -1, 0.0, 0.0, 0.0, 0.0);  // the sink, node 0
  active_ = this;
}

void RevTape::End() {
  if (active_ == this) active_ = nullptr;
}

void RevTape::Grow() {
  capacity_ = capacity_ == 0 ? 4096 : 2 * capacity_;
  nodes_.resize(capacity_);
}

void RevTape::ClearAdjoints() { adj_.assign(size_, 0.0); }

void RevTape::Sweep() {
  double* adj = adj_.data();
  const Node* nodes = nodes_.data();
  for (int k = size_ - 1; k > 0; --k) {
    const double a = adj[k];
    const Node& n = nodes[k];
    adj[n.a] += n.da * a;
    adj[n.b] += n.db * a;
  }
}

void RevTape::ClearTangents() {
  tan_.assign(static_cast<size_t>(kLanes) * size_, 0.0);
}

void RevTape::TangentSweep(int first_op) {
  constexpr int L = kLanes;
  double* tan = tan_.data();
  const Node* nodes = nodes_.data();
  for (int k = first_op; k < size_; ++k) {
    const Node& n = nodes[k];
    const double* ta = tan + L * n.a;
    const double* tb = tan + L * n.b;
    double* t = tan + L * k;
    for (int l = 0; l < L; ++l) t[l] = n.da * ta[l] + n.db * tb[l];
  }
  adj2_.assign(static_cast<size_t>(L) * size_, 0.0);
  double* adj2 = adj2_.data();
  const double* adj = adj_.data();
  for (int k = size_ - 1; k > 0; --k) {
    const Node& n = nodes[k];
    const double a = adj[k];
    const double* a2 = adj2 + L * k;
    const double* ta = tan + L * n.a;
    const double* tb = tan + L * n.b;
    // Both updates computed before either is applied: a and b may be the
    // same node (x * x).
    double ua[L], ub[L];
    for (int l = 0; l < L; ++l) {
      ua[l] = n.da * a2[l] + (n.daa * ta[l] + n.dab * tb[l]) * a;
      ub[l] = n.db * a2[l] + (n.dab * ta[l] + n.dbb * tb[l]) * a;
    }
    double* pa = adj2 + L * n.a;
    for (int l = 0; l < L; ++l) pa[l] += ua[l];
    double* pb = adj2 + L * n.b;
    for (int l = 0; l < L; ++l) pb[l] += ub[l];
  }
}

}  // namespace vertiplan::ocp
