#pragma once

#include <string>

#include "solver/conic/qpsoc_reader.h"

namespace vertiplan::conic {

// Reads the Conic Benchmark Format (CBF versions 1-3: VAR/CON cones F, L+, L-,
// L=, Q, QR; OBJACOORD, OBJBCOORD, ACOORD, BCOORD) into our form:
//   CON L=  -> A row;  L+, L-, Q, QR (and the same VAR cones) -> rows of G
//   (equalities first, then orthant rows, then the SOC blocks in file order;
//   a rotated cone (r1, r2, rest) becomes ((r1+r2)/sqrt2, (r1-r2)/sqrt2, rest)).
// OBJSENSE MAX is turned into MIN by negating the objective; `maximize` in the
// result records it (the reported objective must be negated back).
// Integer markers (INT) are refused; so are PSD, exponential and power cones.
struct CbfFile : ProblemFile {
  bool maximize = false;
};

std::string ReadCbf(const std::string& text, CbfFile* out);
// .cbf or .cbf.gz.
std::string ReadCbfFile(const std::string& path, CbfFile* out);

}  // namespace vertiplan::conic
