#include "proto/dds/wire.h"

#include <fstream>
#include <regex>
#include <sstream>

namespace vertiplan::proto::dds {
namespace {

std::string CheckText(const std::string& xml, const std::string& where) {
  static const std::regex kNoMulticast(
      R"(<AllowMulticast>\s*false\s*</AllowMulticast>)");
  static const std::regex kInterface(
      R"(<NetworkInterface\s[^>]*(address|name)\s*=)");
  if (!std::regex_search(xml, kNoMulticast)) {
    return where + ": must set <AllowMulticast>false</AllowMulticast>";
  }
  if (!std::regex_search(xml, kInterface)) {
    return where +
           ": must pin <General><Interfaces><NetworkInterface address=...>";
  }
  return "";
}

}  // namespace

std::string CheckLoopbackConfig(const char* uri) {
  if (uri == nullptr || *uri == '\0') {
    return "CYCLONEDDS_URI is not set; refusing to start DDS without a "
           "loopback-only config (deploy/config/cyclonedds-loopback.xml)";
  }
  std::string value(uri);
  if (value.find('<') != std::string::npos) {
    return CheckText(value, "CYCLONEDDS_URI (inline)");
  }
  // Cyclone accepts a comma-separated list; every file must be safe, since
  // later ones override earlier ones.
  std::stringstream list(value);
  std::string item;
  int files = 0;
  while (std::getline(list, item, ',')) {
    if (item.empty()) continue;
    std::string path = item;
    if (path.rfind("file://", 0) == 0) path = path.substr(7);
    std::ifstream in(path);
    if (!in) return "CYCLONEDDS_URI: cannot read '" + path + "'";
    std::stringstream text;
    text << in.rdbuf();
    std::string err = CheckText(text.str(), path);
    if (!err.empty()) return err;
    ++files;
  }
  if (files == 0) return "CYCLONEDDS_URI names no config file";
  return "";
}

}  // namespace vertiplan::proto::dds
