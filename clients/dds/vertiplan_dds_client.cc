// vertiplan-dds: publish planning requests and read results over DDS.
//   vertiplan-dds request FILE [--timeout S] [--client-id ID]
//   vertiplan-dds watch --site ID [--timeout S] [--count N]
#include <CLI/CLI.hpp>

#include <fstream>
#include <iostream>
#include <sstream>

#include "clients/dds/dds_client.h"

namespace {

int RunRequest(const std::string& file, double timeout_s,
               const std::string& client_id) {
  std::ifstream in(file);
  if (!in) {
    std::cerr << "vertiplan-dds: cannot read '" << file << "'\n";
    return 2;
  }
  std::stringstream text;
  text << in.rdbuf();
  auto body = nlohmann::json::parse(text.str(), nullptr, false);
  if (body.is_discarded() || !body.is_object()) {
    std::cerr << "vertiplan-dds: '" << file << "' is not a JSON object\n";
    return 2;
  }
  std::string error;
  auto client = vertiplan::clients::dds::DdsClient::Create(&error);
  if (!client) {
    std::cerr << "vertiplan-dds: " << error << "\n";
    return 2;
  }
  auto result = client->Request(
      std::move(body),
      std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)),
      client_id, &error);
  if (!result) {
    std::cerr << "vertiplan-dds: " << error << "\n";
    return 3;
  }
  std::cout << result->response.dump(2) << "\n";
  return result->status_code == 0 ? 0 : 1;
}

int RunWatch(const std::string& site, double timeout_s, int count) {
  std::string error;
  auto client = vertiplan::clients::dds::DdsClient::Create(&error);
  if (!client) {
    std::cerr << "vertiplan-dds: " << error << "\n";
    return 2;
  }
  int printed = 0;
  client->Watch(
      site, std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000)),
      [&](const vertiplan::clients::dds::DdsClient::Result& r) {
        std::cout << r.response.dump() << std::endl;
        ++printed;
        return count <= 0 || printed < count;
      });
  return (count > 0 && printed < count) ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vertiplan-dds: the fleet-manager client of vertiplan over DDS"};
  app.require_subcommand(1);
  std::string file, client_id = "vertiplan-dds", site;
  double timeout_s = 60.0;
  int count = 0;
  auto* req = app.add_subcommand(
      "request",
      "publish a v1 request from FILE, wait for its result, print it");
  req->add_option("FILE", file, "v1 request JSON")->required();
  req->add_option("--timeout", timeout_s, "seconds to wait for the result");
  req->add_option("--client-id", client_id, "client id carried in the request");
  auto* watch =
      app.add_subcommand("watch", "print every result of a site as JSON lines");
  watch->add_option("--site", site, "site id")->required();
  watch->add_option("--timeout", timeout_s, "seconds to watch (default 60)");
  watch->add_option("--count", count, "stop after N results (0: no limit)");
  CLI11_PARSE(app, argc, argv);
  if (req->parsed()) return RunRequest(file, timeout_s, client_id);
  return RunWatch(site, timeout_s, count);
}
