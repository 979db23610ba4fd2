#pragma once

#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

namespace vertiplan::api {

// Writes a response "trajectory" as one CSV table, one row per sample.
// The trajectory is {"phases": [phase, ...]} (or a single phase object);
// a phase's sample count N is the length of its "t" array, else of its
// first numeric array, else of its first array of numeric rows. Columns:
// "phase" (the phase's "name" or index), then every member that is an array of
// N numbers (column <member>) or of N equal-length numeric rows (columns
// <member>[0], <member>[1], ...), in order of first appearance over all phases;
// a cell a phase lacks is empty. Other members are skipped. Returns "" or a
// message saying why nothing could be written (no phases, no numeric columns).
std::string WriteTrajectoryCsv(const nlohmann::json& trajectory,
                               std::ostream& out);

}  // namespace vertiplan::api
