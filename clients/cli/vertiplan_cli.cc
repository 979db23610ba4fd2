// vertiplan-cli: submit, watch, cancel and fetch plans over the HTTP API.
#include <CLI/CLI.hpp>

#include <iostream>

#include "clients/cli/cli_commands.h"
#include "clients/cpp/client_options.h"

int main(int argc, char** argv) {
  using namespace vertiplan::cli;
  CLI::App app{
      "vertiplan-cli: operations client for the vertiplan daemon (HTTP API "
      "v1).\nExit codes: 0 plan ok, 1 plan finished but not ok, 2 usage, "
      "3 daemon error (problem+json), 4 daemon unreachable or timed out, "
      "5 cannot write an output file."};
  app.require_subcommand(1);
  GlobalArgs g;
  g.url = vertiplan::client::DefaultUrl();
  app.add_option("--url", g.url,
                 "daemon URL (default: $VERTIPLAN_URL, else "
                 "http://127.0.0.1:8080)")
      ->capture_default_str();
  app.add_flag("--json", g.json, "print the daemon's JSON instead of a table");

  std::string file, id, csv, geojson, list_site, list_state;
  bool wait = false;
  int wait_timeout_s = 600;
  SiteArgs site;

  auto* submit = app.add_subcommand("submit", "submit a plan request (JSON)");
  submit->add_option("FILE", file, "request file, - for stdin")->required();
  submit->add_flag("--wait", wait, "wait for the plan to finish");
  submit->add_option("--timeout", wait_timeout_s, "seconds to wait with --wait")
      ->capture_default_str();

  auto* status = app.add_subcommand("status", "show a plan's state");
  status->add_option("ID", id, "plan id")->required();

  auto* cancel = app.add_subcommand("cancel", "cancel a plan");
  cancel->add_option("ID", id, "plan id")->required();

  auto* result = app.add_subcommand("result", "show or export a finished plan");
  result->add_option("ID", id, "plan id")->required();
  result->add_option("--csv", csv, "write the trajectory as CSV");
  result->add_option("--geojson", geojson, "write the trajectory as GeoJSON");
  result->add_option("--site", site.site_file,
                     "JSON file with the site reference point (a \"site\" "
                     "object, or a request that has one)");
  result->add_option("--lat", site.lat_deg, "site latitude, degrees");
  result->add_option("--lon", site.lon_deg, "site longitude, degrees");
  result->add_option("--elevation", site.elevation_m, "site elevation, m");
  result->add_option("--heading", site.heading_deg,
                     "approach heading, degrees true");
  result
      ->add_option("--anchor", site.anchor,
                   "end: the trajectory ends at the site; origin: its frame "
                   "origin is the site")
      ->check(CLI::IsMember({"end", "origin"}))
      ->capture_default_str();

  auto* watch = app.add_subcommand("watch", "follow a plan's progress");
  watch->add_option("ID", id, "plan id")->required();
  watch->add_option("--timeout", wait_timeout_s, "seconds to follow")
      ->capture_default_str();

  auto* list = app.add_subcommand("list", "list recent plans");
  list->add_option("--site", list_site, "only this site");
  list->add_option("--state", list_state, "only this state");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }
  auto& out = std::cout;
  auto& err = std::cerr;
  if (*submit) return RunSubmit(g, file, wait, wait_timeout_s, out, err);
  if (*status) return RunStatus(g, id, out, err);
  if (*cancel) return RunCancel(g, id, out, err);
  if (*result) return RunResult(g, id, csv, geojson, site, out, err);
  if (*watch) return RunWatch(g, id, wait_timeout_s, out, err);
  if (*list) return RunList(g, list_site, list_state, out, err);
  return kExitUsage;
}
