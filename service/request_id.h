#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace vertiplan::service {

// FNV-1a 64 of bytes: the idempotency fingerprint of a canonical body.
std::uint64_t Fingerprint(std::string_view bytes);
// Ids we accept from clients: 1..128 of [A-Za-z0-9._:-].
bool IsValidRequestId(std::string_view id);

}  // namespace vertiplan::service
