#include "solver/transcription/variable_layout.h"

namespace vertiplan::transcription {

VariableLayout::VariableLayout(const ocp::MultiPhaseProblem& problem,
                               const Mesh& mesh) {
  int offset = 0;
  for (int p = 0; p < problem.num_phases(); ++p) {
    node_offset_.push_back(offset);
    num_nodes_.push_back(mesh.num_nodes(p));
    nx_.push_back(problem.phases[p].num_states());
    nu_.push_back(problem.phases[p].num_controls());
    offset += num_nodes_.back() * (nx_.back() + nu_.back());
  }
  duration_offset_ = offset;
}

}  // namespace vertiplan::transcription
