#pragma once

#include <string>

namespace vertiplan::conic {

// Decompresses a gzip file image (RFC 1952; one or more members, DEFLATE
// RFC 1951), verifying each member's CRC-32 and length. Returns "" or an
// error message.
std::string Gunzip(const std::string& compressed, std::string* out);

// Reads a whole file; a name ending in ".gz" is decompressed.
std::string ReadMaybeGzippedFile(const std::string& path, std::string* out);

}  // namespace vertiplan::conic
