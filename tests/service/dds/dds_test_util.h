#pragma once

// Running the vertiplan-dds client (and shell commands) from the DDS tests.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace vertiplan::service::dds_testing {

inline const std::string kClient =
    std::string(VERTIPLAN_BINARY_DIR) + "/clients/dds/vertiplan-dds";
inline const std::string kLoopbackUri =
    std::string("file://") + VERTIPLAN_SOURCE_DIR +
    "/deploy/config/cyclonedds-loopback.xml";

struct CommandRun {
  int exit_code = -1;
  std::string out;
};

inline CommandRun RunCommand(const std::string& cmd) {
  CommandRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// Writes body to a fresh temporary file and returns its path.
inline std::string WriteTemp(const nlohmann::json& body) {
  char name[] = "/tmp/vertiplan-dds-test-XXXXXX";
  int fd = mkstemp(name);
  if (fd >= 0) close(fd);
  std::ofstream(name) << body.dump();
  return name;
}

// `vertiplan-dds request` on body, with the loopback config.
inline CommandRun RequestOverDds(const nlohmann::json& body, int timeout_s) {
  std::string file = WriteTemp(body);
  CommandRun r = RunCommand("CYCLONEDDS_URI=" + kLoopbackUri + " " + kClient +
                            " request " + file + " --timeout " +
                            std::to_string(timeout_s));
  std::remove(file.c_str());
  return r;
}

}  // namespace vertiplan::service::dds_testing
