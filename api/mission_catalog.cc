#include "api/mission_catalog.h"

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

const MissionCatalog& BuiltinMissions() {
  static const RegistryCatalog catalog;
  return catalog;
}

}  // namespace vertiplan::api
