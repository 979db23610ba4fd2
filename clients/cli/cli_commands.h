#pragma once

#include <iosfwd>
#include <optional>
#include <string>

namespace vertiplan::cli {

// Exit codes of vertiplan-cli (also in its --help and docs/clients.md).
inline constexpr int kExitOk = 0;           // done, plan status "ok"
inline constexpr int kExitNotOk = 1;        // done, but failed/cancelled/...
inline constexpr int kExitUsage = 2;        // bad arguments or input file
inline constexpr int kExitDaemon = 3;       // the daemon answered an error
inline constexpr int kExitTransport = 4;    // no usable answer (down, timeout)
inline constexpr int kExitWriteFailed = 5;  // --csv/--geojson could not write

struct GlobalArgs {
  std::string url;
  bool json = false;
};

struct SiteArgs {
  std::string site_file;  // JSON: a "site" object or a request holding one
  std::optional<double> lat_deg, lon_deg, elevation_m, heading_deg;
  std::string anchor = "end";
};

int RunSubmit(const GlobalArgs& g, const std::string& file, bool wait,
              int wait_timeout_s, std::ostream& out, std::ostream& err);
int RunStatus(const GlobalArgs& g, const std::string& id, std::ostream& out,
              std::ostream& err);
int RunCancel(const GlobalArgs& g, const std::string& id, std::ostream& out,
              std::ostream& err);
int RunResult(const GlobalArgs& g, const std::string& id,
              const std::string& csv_path, const std::string& geojson_path,
              const SiteArgs& site, std::ostream& out, std::ostream& err);
int RunWatch(const GlobalArgs& g, const std::string& id, int timeout_s,
             std::ostream& out, std::ostream& err);
int RunList(const GlobalArgs& g, const std::string& site,
            const std::string& state, std::ostream& out, std::ostream& err);

}  // namespace vertiplan::cli
