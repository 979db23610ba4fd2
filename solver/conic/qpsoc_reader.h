#pragma once

#include <istream>
#include <optional>
#include <string>

#include "solver/conic/problem.h"

namespace vertiplan::conic {

// A problem read from a file, with the reference data the file carries.
struct ProblemFile {
  std::string name;
  Problem problem;
  std::string expected_status;  // "optimal", "primal_infeasible", ... or ""
  std::optional<double> reference_objective;
};

// Reads the QPSOC text format (see tests/data/testsets/README.md). Returns ""
// or an error message naming the section.
std::string ReadQpsoc(std::istream& in, ProblemFile* out);
// A path ending in ".gz" is decompressed first.
std::string ReadQpsocFile(const std::string& path, ProblemFile* out);

}  // namespace vertiplan::conic
