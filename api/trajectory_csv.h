#pragma once

#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

namespace vertiplan::api {

// Writes a response "trajectory" as one CSV table, one row per sample.
// The trajectory is {"phases": [phase, ...]} (or a single phase object).
// A phase's sample count N is the length of its "t" array, else of its
// first numeric array, else of its first array of numeric rows.
// Columns: "phase" (the phase's "name" or index), then, in order of first
// appearance over all phases (members in key order, nested objects
// flattened as "a.b"):
//   - an array of N numbers: column <member>;
//   - an array of N equal-length numeric rows (one per sample; preferred):
//     columns <member>[0], <member>[1], ...;
//   - an array of m != N numeric arrays of length N (one per component, as
//     an nx-by-N matrix stored row-wise): columns <member>[0..m-1].
// A cell a phase lacks is empty; other members are skipped. Returns "" or a
// message saying why nothing could be written.
std::string WriteTrajectoryCsv(const nlohmann::json& trajectory,
                               std::ostream& out);

}  // namespace vertiplan::api
