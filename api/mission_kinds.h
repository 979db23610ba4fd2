#pragma once

#include <array>
#include <string_view>

namespace vertiplan::api {

// Mission kinds the v1 contract documents (ARCHITECTURE.md, solver/missions).
// A documented kind without a registered handler fails with not_implemented;
// any other kind with unknown_mission_kind.
inline constexpr std::array<std::string_view, 4> kDocumentedMissionKinds = {
    "cruise_descent", "runway_landing", "vtol_takeoff", "vtol_landing"};

inline bool IsDocumentedMissionKind(std::string_view kind) {
  for (auto k : kDocumentedMissionKinds) {
    if (k == kind) return true;
  }
  return false;
}

}  // namespace vertiplan::api
