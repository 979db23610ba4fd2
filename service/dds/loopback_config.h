#pragma once

#include <string>

namespace vertiplan::service::dds {

// The DDS side refuses to start unless CYCLONEDDS_URI names a config that
// keeps Cyclone off the network: multicast disabled and an explicit
// interface. Without one, Cyclone multicasts on the machine's network card.
// Returns "" when `uri` (the CYCLONEDDS_URI value, may be null) is safe,
// otherwise the reason it is refused.
std::string CheckLoopbackConfig(const char* uri);

}  // namespace vertiplan::service::dds
