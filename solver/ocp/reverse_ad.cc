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

void RevTape::ClearTangents() { tan_.assign(size_, 0.0); }

void RevTape::TangentSweep(int first_op) {
  double* tan = tan_.data();
  const Node* nodes = nodes_.data();
  for (int k = first_op; k < size_; ++k) {
    const Node& n = nodes[k];
    tan[k] = n.da * tan[n.a] + n.db * tan[n.b];
  }
  tan[0] = 0.0;
  adj2_.assign(size_, 0.0);
  double* adj2 = adj2_.data();
  const double* adj = adj_.data();
  for (int k = size_ - 1; k > 0; --k) {
    const Node& n = nodes[k];
    const double a = adj[k], a2 = adj2[k];
    const double ta = tan[n.a], tb = tan[n.b];
    adj2[n.a] += n.da * a2 + (n.daa * ta + n.dab * tb) * a;
    adj2[n.b] += n.db * a2 + (n.dab * ta + n.dbb * tb) * a;
  }
}

}  // namespace vertiplan::ocp
