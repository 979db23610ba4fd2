#include "api/mission_registry.h"

#include "api/missions/cruise_descent.h"
#include "api/missions/runway_landing.h"
#include "api/missions/vtol_landing.h"
#include "api/missions/vtol_takeoff.h"

namespace vertiplan::api {
namespace {

// Every mission kind of this build, in the order GET /v1/missions lists them.
const std::vector<std::unique_ptr<MissionHandler>>& Handlers() {
  static const auto* handlers = [] {
    auto* v = new std::vector<std::unique_ptr<MissionHandler>>();
    v->push_back(std::make_unique<CruiseDescentHandler>());
    v->push_back(std::make_unique<RunwayLandingHandler>());
    v->push_back(std::make_unique<VtolTakeoffHandler>());
    v->push_back(std::make_unique<VtolLandingHandler>());
    return v;
  }();
  return *handlers;
}

}  // namespace

const MissionHandler* FindMissionHandler(std::string_view kind) {
  for (const auto& h : Handlers()) {
    if (h->kind() == kind) return h.get();
  }
  return nullptr;
}

std::vector<const MissionHandler*> AllMissionHandlers() {
  std::vector<const MissionHandler*> out;
  for (const auto& h : Handlers()) out.push_back(h.get());
  return out;
}

}  // namespace vertiplan::api
