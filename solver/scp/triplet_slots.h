#pragma once

#include <Eigen/SparseCore>
#include <vector>

#include "solver/conic/problem.h"

namespace vertiplan::scp {

// Position in m's value array of every triplet's entry. A subproblem emits
// its entries in a fixed order: the triplets build the pattern once, and
// later assemblies write values straight into these slots.
std::vector<int> TripletSlots(const conic::SparseMatrix& m,
                              const std::vector<Eigen::Triplet<double>>& trip);

}  // namespace vertiplan::scp
