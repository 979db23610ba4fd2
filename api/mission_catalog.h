#pragma once

#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "api/mission_handler.h"

namespace vertiplan::api {

// Where validation and the pipeline look mission kinds up. The product uses
// BuiltinMissions() (api/mission_registry.cc); unit tests pass their own.
class MissionCatalog {
 public:
  virtual ~MissionCatalog() = default;
  virtual const MissionHandler* Find(std::string_view kind) const = 0;
  virtual std::vector<const MissionHandler*> All() const = 0;
};

// For GET /v1/missions: {"missions": [{"kind": ..., "parameters":
// Describe()}, ...]} in registry order, plus "documented_kinds" (every kind
// the v1 contract names, implemented or not).
nlohmann::json DescribeMissions(const MissionCatalog& missions);

// The handlers registered in this build (FindMissionHandler /
// AllMissionHandlers).
const MissionCatalog& BuiltinMissions();

}  // namespace vertiplan::api
