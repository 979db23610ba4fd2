#include "proto/dds/wire.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace vertiplan::proto::dds {
namespace {

std::string WriteTemp(const std::string& text) {
  char name[] = "/tmp/vertiplan-dds-XXXXXX";
  int fd = mkstemp(name);
  EXPECT_GE(fd, 0);
  close(fd);
  std::ofstream(name) << text;
  return name;
}

TEST(LoopbackConfig, RefusesUnsetOrEmpty) {
  EXPECT_NE(CheckLoopbackConfig(nullptr).find("not set"), std::string::npos);
  EXPECT_NE(CheckLoopbackConfig("").find("not set"), std::string::npos);
}

TEST(LoopbackConfig, AcceptsTheShippedConfig) {
  std::string uri = std::string("file://") + VERTIPLAN_SOURCE_DIR +
                    "/deploy/config/cyclonedds-loopback.xml";
  EXPECT_EQ(CheckLoopbackConfig(uri.c_str()), "");
}

TEST(LoopbackConfig, RefusesMissingFile) {
  EXPECT_NE(CheckLoopbackConfig("file:///nonexistent/cyclone.xml")
                .find("cannot read"),
            std::string::npos);
}

TEST(LoopbackConfig, RefusesMulticast) {
  std::string path = WriteTemp(
      "<CycloneDDS><Domain><General><Interfaces><NetworkInterface "
      "address=\"127.0.0.1\"/></Interfaces><AllowMulticast>true</"
      "AllowMulticast></General></Domain></CycloneDDS>");
  EXPECT_NE(CheckLoopbackConfig(path.c_str()).find("AllowMulticast"),
            std::string::npos);
  std::remove(path.c_str());
}

TEST(LoopbackConfig, RefusesUnpinnedInterface) {
  std::string path = WriteTemp(
      "<CycloneDDS><Domain><General><AllowMulticast>false</AllowMulticast>"
      "</General></Domain></CycloneDDS>");
  EXPECT_NE(CheckLoopbackConfig(path.c_str()).find("NetworkInterface"),
            std::string::npos);
  std::remove(path.c_str());
}

TEST(LoopbackConfig, ChecksEveryFileOfAList) {
  std::string good = std::string(VERTIPLAN_SOURCE_DIR) +
                     "/deploy/config/cyclonedds-loopback.xml";
  std::string bad = WriteTemp("<CycloneDDS/>");
  std::string list = good + "," + bad;
  EXPECT_NE(CheckLoopbackConfig(list.c_str()), "");
  std::remove(bad.c_str());
}

TEST(LoopbackConfig, InlineFragment) {
  EXPECT_EQ(
      CheckLoopbackConfig(
          "<General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
          "</Interfaces><AllowMulticast>false</AllowMulticast></General>"),
      "");
  EXPECT_NE(CheckLoopbackConfig("<General></General>"), "");
}

}  // namespace
}  // namespace vertiplan::proto::dds
