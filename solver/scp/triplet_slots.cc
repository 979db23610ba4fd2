#include "solver/scp/triplet_slots.h"

#include <algorithm>

namespace vertiplan::scp {

std::vector<int> TripletSlots(const conic::SparseMatrix& m,
                              const std::vector<Eigen::Triplet<double>>& trip) {
  std::vector<int> slots(trip.size());
  const int* outer = m.outerIndexPtr();
  const int* inner = m.innerIndexPtr();
  for (size_t k = 0; k < trip.size(); ++k) {
    const int c = trip[k].col();
    const int* b = inner + outer[c];
    const int* e = inner + outer[c + 1];
    slots[k] = static_cast<int>(std::lower_bound(b, e, trip[k].row()) - inner);
  }
  return slots;
}

}  // namespace vertiplan::scp
