#pragma once

#include <string>

#include "solver/conic/qpsoc_reader.h"

namespace vertiplan::conic {

// Writes the QPSOC text format (tests/data/testsets/README.md) that
// ReadQpsoc() reads: unlike CBF it keeps the quadratic objective, and values
// are printed with 17 significant digits, so a file reads back bit for bit.
// Only P's upper triangle is written. STATUS / REFOBJ are written when set.
// Returns "" or an error message (the problem's Validate() message).
std::string WriteQpsoc(const ProblemFile& file, std::string* text);
std::string WriteQpsocFile(const ProblemFile& file, const std::string& path);

}  // namespace vertiplan::conic
