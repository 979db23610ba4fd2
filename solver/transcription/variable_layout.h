#pragma once

#include <vector>

#include "solver/ocp/multi_phase_problem.h"
#include "solver/transcription/mesh.h"

namespace vertiplan::transcription {

// Where each decision lives in the flat vector: per phase, per node the
// states then the controls; after all nodes one duration per phase.
class VariableLayout {
 public:
  VariableLayout() = default;
  VariableLayout(const ocp::MultiPhaseProblem& problem, const Mesh& mesh);

  int num_phases() const { return static_cast<int>(node_offset_.size()); }
  int num_nodes(int p) const { return num_nodes_[p]; }
  int nx(int p) const { return nx_[p]; }
  int nu(int p) const { return nu_[p]; }
  int state(int p, int k) const {
    return node_offset_[p] + k * (nx_[p] + nu_[p]);
  }
  int control(int p, int k) const { return state(p, k) + nx_[p]; }
  int duration(int p) const { return duration_offset_ + p; }
  int size() const { return duration_offset_ + num_phases(); }

 private:
  std::vector<int> node_offset_, num_nodes_, nx_, nu_;
  int duration_offset_ = 0;
};

}  // namespace vertiplan::transcription
