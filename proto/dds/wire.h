#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <string>

namespace vertiplan::proto::dds {

// Copies src into a bounded IDL string (char[N]), truncating and always
// terminating.
template <std::size_t N>
void CopyBounded(char (&dst)[N], const std::string& src) {
  const std::size_t n = std::min(src.size(), N - 1);
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

// Every DDS process of ours refuses to start unless CYCLONEDDS_URI names a
// config that keeps Cyclone off the network: multicast disabled and an
// explicit interface. Without one, Cyclone multicasts on the machine's
// network card. Returns "" when `uri` (the CYCLONEDDS_URI value, may be
// null) is safe, otherwise the reason it is refused.
std::string CheckLoopbackConfig(const char* uri);

}  // namespace vertiplan::proto::dds
