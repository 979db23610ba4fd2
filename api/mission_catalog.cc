#include "api/mission_catalog.h"

#include "api/mission_kinds.h"
#include "api/mission_registry.h"

namespace vertiplan::api {
namespace {

class RegistryCatalog final : public MissionCatalog {
 public:
  const MissionHandler* Find(std::string_view kind) const override {
    return FindMissionHandler(kind);
  }
  std::vector<const MissionHandler*> All() const override {
    return AllMissionHandlers();
  }
};

}  // namespace

nlohmann::json DescribeMissions(const MissionCatalog& missions) {
  nlohmann::json list = nlohmann::json::array();
  for (const MissionHandler* h : missions.All()) {
    list.push_back({{"kind", h->kind()}, {"parameters", h->Describe()}});
  }
  nlohmann::json documented = nlohmann::json::array();
  for (auto k : kDocumentedMissionKinds) documented.push_back(k);
  return {{"missions", std::move(list)},
          {"documented_kinds", std::move(documented)}};
}

const MissionCatalog& BuiltinMissions() {
  static const RegistryCatalog catalog;
  return catalog;
}

}  // namespace vertiplan::api
