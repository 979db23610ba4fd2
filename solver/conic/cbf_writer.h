#pragma once

#include <string>

#include "solver/conic/problem.h"

namespace vertiplan::conic {

// Writes a problem in the Conic Benchmark Format (version 3), readable by
// ReadCbf(): equalities as one L= block, the orthant as L+, each SOC as Q
// (constraints written as a x + b in K: A x - b in L=, h - G x in L+ / Q).
// CBF has no quadratic objective: a nonzero P is written as an epigraph
// variable t (the last variable) with 1/2 x'Px <= t through the rotated cone
// (t, 1, F x) in QR, 2 t >= ||F x||^2, P = F'F. F is exact (square roots) for
// a diagonal P, and from a pivoted dense LDL' of the support of P otherwise
// (refused above 2000 coupled variables). Values are printed with 17
// significant digits, so a P = 0 problem reads back bit for bit.
// Returns "" or an error message.
std::string WriteCbf(const Problem& problem, std::string* text);
std::string WriteCbfFile(const Problem& problem, const std::string& path);

}  // namespace vertiplan::conic
