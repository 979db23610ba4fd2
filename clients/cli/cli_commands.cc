#include "clients/cli/cli_commands.h"

#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "api/trajectory_csv.h"
#include "clients/cpp/geojson_export.h"
#include "clients/cpp/plan_client.h"
#include "clients/cpp/plan_summary.h"

namespace vertiplan::cli {

using client::Client;
using client::ClientError;
using client::ClientOptions;
using client::Job;
using nlohmann::json;

namespace {

// The longest Prefer: wait asked for in one request; the rest is polled.
constexpr int kMaxInlineWaitS = 10;

Client MakeClient(const GlobalArgs& g) {
  ClientOptions o;
  o.url = g.url;
  return Client(o);
}

int Fail(const ClientError& e, std::ostream& err) {
  err << "vertiplan-cli: " << e.ToString() << '\n';
  if (e.code == "invalid_argument") return kExitUsage;
  return e.from_daemon() ? kExitDaemon : kExitTransport;
}

// 0 when the job finished with an "ok" plan, 1 for any other end state.
int ExitFor(const Job& job) {
  if (!job.done()) return kExitOk;
  if (job.state == client::JobState::kSucceeded && job.has_result() &&
      job.result.value("status", "") == "ok") {
    return kExitOk;
  }
  return kExitNotOk;
}

void PrintJob(const GlobalArgs& g, const Job& job, std::ostream& out) {
  if (g.json) {
    out << job.raw.dump(2) << '\n';
  } else {
    out << client::FormatSummary(client::Summarise(job));
  }
}

bool ReadFile(const std::string& path, std::string* text) {
  std::ifstream in;
  std::istream* src = &std::cin;
  if (path != "-") {
    in.open(path, std::ios::binary);
    if (!in) return false;
    src = &in;
  }
  text->assign(std::istreambuf_iterator<char>(*src),
               std::istreambuf_iterator<char>());
  return !src->bad();
}

bool WriteFile(const std::string& path, const std::string& text,
               std::ostream& err) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) {
    err << "vertiplan-cli: cannot write " << path << '\n';
    return false;
  }
  return true;
}

// Flags first, then --site FILE, then the job's echoed request, then the
// result. "" or why no reference point was found.
std::string ResolveSite(const SiteArgs& a, const Job& job,
                        client::SiteReference* site) {
  json found = nullptr;
  if (!a.site_file.empty()) {
    std::string text;
    if (!ReadFile(a.site_file, &text)) return "cannot read " + a.site_file;
    json j = json::parse(text, nullptr, false);
    if (j.is_discarded()) return a.site_file + " is not JSON";
    found = j.contains("site") ? j["site"] : j;
  } else {
    // The job's "site" is the site id (a string); the reference point may
    // be echoed as "site_reference", or inside an echoed "request".
    for (const json* src : {&job.raw, &job.result}) {
      if (!src->is_object()) continue;
      if (auto it = src->find("site_reference");
          it != src->end() && it->is_object()) {
        found = *it;
        break;
      }
      if (auto it = src->find("request"); it != src->end() && it->is_object() &&
                                          it->contains("site") &&
                                          (*it)["site"].is_object()) {
        found = (*it)["site"];
        break;
      }
      if (auto it = src->find("site"); it != src->end() && it->is_object()) {
        found = *it;
        break;
      }
    }
  }
  client::SiteReference s;
  if (found.is_object()) {
    if (auto why = client::SiteReferenceFromJson(found, &s); !why.empty()) {
      return why;
    }
  } else if (!a.lat_deg || !a.lon_deg) {
    return "no site reference point: give --lat and --lon (and --elevation, "
           "--heading), or --site FILE, or put \"site\": {\"lat_deg\", "
           "\"lon_deg\", \"elevation_m\", \"heading_deg\"} in the request";
  }
  if (a.lat_deg) s.lat_deg = *a.lat_deg;
  if (a.lon_deg) s.lon_deg = *a.lon_deg;
  if (a.elevation_m) s.elevation_m = *a.elevation_m;
  if (a.heading_deg) s.heading_deg = *a.heading_deg;
  if (auto why = s.Validate(); !why.empty()) return why;
  *site = s;
  return "";
}

}  // namespace

int RunSubmit(const GlobalArgs& g, const std::string& file, bool wait,
              int wait_timeout_s, std::ostream& out, std::ostream& err) {
  std::string text;
  if (!ReadFile(file, &text)) {
    err << "vertiplan-cli: cannot read " << file << '\n';
    return kExitUsage;
  }
  const json request = json::parse(text, nullptr, false);
  if (request.is_discarded()) {
    err << "vertiplan-cli: " << file << " is not JSON\n";
    return kExitUsage;
  }
  Client c = MakeClient(g);
  const int inline_wait =
      wait ? std::max(1, std::min(kMaxInlineWaitS, wait_timeout_s)) : 0;
  auto sub = c.Submit(request, inline_wait);
  if (!sub.ok()) return Fail(sub.error, err);
  Job job = sub.value->job;
  if (wait && !job.done()) {
    client::WaitOptions w;
    w.timeout_s = std::max(1, wait_timeout_s - inline_wait);
    auto done = c.Wait(job.id, w);
    if (!done.ok()) return Fail(done.error, err);
    job = *done.value;
  }
  if (!g.json && !job.done()) {
    out << "accepted " << job.id << " (" << client::ToString(job.state) << ")";
    if (!sub.value->location.empty()) out << " at " << sub.value->location;
    out << '\n';
    return kExitOk;
  }
  PrintJob(g, job, out);
  return ExitFor(job);
}

int RunStatus(const GlobalArgs& g, const std::string& id, std::ostream& out,
              std::ostream& err) {
  Client c = MakeClient(g);
  auto job = c.Get(id);
  if (!job.ok()) return Fail(job.error, err);
  PrintJob(g, *job.value, out);
  return job.value->done() ? ExitFor(*job.value) : kExitOk;
}

int RunCancel(const GlobalArgs& g, const std::string& id, std::ostream& out,
              std::ostream& err) {
  Client c = MakeClient(g);
  auto job = c.Cancel(id);
  if (!job.ok()) return Fail(job.error, err);
  if (g.json) {
    out << job.value->raw.dump(2) << '\n';
  } else {
    out << "cancel requested for " << job.value->id << ": now "
        << client::ToString(job.value->state) << '\n';
  }
  return kExitOk;
}

int RunResult(const GlobalArgs& g, const std::string& id,
              const std::string& csv_path, const std::string& geojson_path,
              const SiteArgs& site, std::ostream& out, std::ostream& err) {
  Client c = MakeClient(g);
  auto got = c.Get(id);
  if (!got.ok()) return Fail(got.error, err);
  const Job& job = *got.value;
  if (!job.has_result()) {
    err << "vertiplan-cli: plan " << id << " has no result yet (state "
        << client::ToString(job.state) << ")\n";
    return kExitNotOk;
  }
  if (!csv_path.empty()) {
    std::ostringstream csv;
    const std::string why =
        api::WriteTrajectoryCsv(job.result.value("trajectory", json()), csv);
    if (!why.empty()) {
      err << "vertiplan-cli: no CSV: " << why << '\n';
      return kExitWriteFailed;
    }
    if (!WriteFile(csv_path, csv.str(), err)) return kExitWriteFailed;
  }
  if (!geojson_path.empty()) {
    client::SiteReference ref;
    if (auto why = ResolveSite(site, job, &ref); !why.empty()) {
      err << "vertiplan-cli: no GeoJSON: " << why << '\n';
      return kExitUsage;
    }
    client::GeoJsonOptions o;
    o.anchor = site.anchor == "origin" ? client::GeoAnchor::kOrigin
                                       : client::GeoAnchor::kEnd;
    json fc;
    if (auto why = client::ExportGeoJson(job.result, ref, o, &fc);
        !why.empty()) {
      err << "vertiplan-cli: no GeoJSON: " << why << '\n';
      return kExitWriteFailed;
    }
    if (!WriteFile(geojson_path, fc.dump(1) + "\n", err)) {
      return kExitWriteFailed;
    }
  }
  if (g.json) {
    out << job.result.dump(2) << '\n';
  } else {
    out << client::FormatSummary(client::Summarise(job));
  }
  return ExitFor(job);
}

int RunWatch(const GlobalArgs& g, const std::string& id, int timeout_s,
             std::ostream& out, std::ostream& err) {
  Client c = MakeClient(g);
  client::WaitOptions w;
  w.initial_interval_s = 0.2;
  w.backoff_factor = 1.0;  // steady polling: a human is watching
  w.max_interval_s = 0.2;
  w.timeout_s = std::max(1, timeout_s);
  auto done = c.Wait(id, w, [&](const Job& j) {
    if (g.json) {
      json line = {{"id", j.id}, {"state", client::ToString(j.state)}};
      if (j.iteration) line["iteration"] = *j.iteration;
      if (j.objective) line["objective"] = *j.objective;
      out << line.dump() << '\n' << std::flush;
      return;
    }
    out << client::ToString(j.state);
    if (j.iteration) out << "  iteration " << *j.iteration;
    if (j.objective) out << "  objective " << *j.objective;
    out << '\n' << std::flush;
  });
  if (!done.ok()) return Fail(done.error, err);
  if (!g.json) out << client::FormatSummary(client::Summarise(*done.value));
  return ExitFor(*done.value);
}

int RunList(const GlobalArgs& g, const std::string& site,
            const std::string& state, std::ostream& out, std::ostream& err) {
  Client c = MakeClient(g);
  auto jobs = c.List(site, state);
  if (!jobs.ok()) return Fail(jobs.error, err);
  if (g.json) {
    json arr = json::array();
    for (const auto& j : *jobs.value) arr.push_back(j.raw);
    out << arr.dump(2) << '\n';
    return kExitOk;
  }
  for (const auto& j : *jobs.value) {
    const auto s = client::Summarise(j);
    out << j.id << "  " << s.state << "  "
        << (s.status.empty() ? "-" : s.status) << '\n';
  }
  return kExitOk;
}

}  // namespace vertiplan::cli
