#pragma once

#include <memory>
#include <string_view>
#include <vector>

#include "api/mission_handler.h"

namespace vertiplan::api {

// The mission kinds this build knows. Handlers register in mission_registry.cc.
const MissionHandler* FindMissionHandler(std::string_view kind);
std::vector<const MissionHandler*> AllMissionHandlers();

}  // namespace vertiplan::api
