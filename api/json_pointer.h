#pragma once

#include <string>
#include <string_view>

namespace vertiplan::api {

// RFC 6901: "~" -> "~0", "/" -> "~1" inside one reference token.
std::string EscapePointerToken(std::string_view token);

// parent + "/" + escaped token; parent "" is the whole document.
std::string AppendPointer(std::string_view parent, std::string_view token);
std::string AppendPointer(std::string_view parent, std::size_t index);

}  // namespace vertiplan::api
