#pragma once

#include <string>
#include <string_view>

namespace vertiplan::api {

// A random (version 4, RFC 9562) UUID in lower-case canonical form,
// e.g. "3f2b8c1e-9d4a-4c7b-8e21-0a5f6d7c8b9e". Thread-safe.
std::string GenerateUuidV4();

// True for the canonical 8-4-4-4-12 hex form (any version, either case).
bool IsCanonicalUuid(std::string_view text);

}  // namespace vertiplan::api
