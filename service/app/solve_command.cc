// `vertiplan solve REQUEST.json`: one planning request, in-process.
// stdout carries only the response JSON; everything else goes to stderr.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>

#include "api/error_codes.h"
#include "api/plan_codec.h"
#include "api/problem_details.h"
#include "api/run_plan.h"
#include "api/trajectory_csv.h"
#include "api/uuid.h"
#include "service/app/commands.h"

namespace vertiplan::app {
namespace {

// Exit codes, documented in docs/api.md and the subcommand's --help.
constexpr int kExitOk = 0;
constexpr int kExitNotOk = 1;  // solved, but status is not "ok"
constexpr int kExitInvalid = 3;
constexpr int kExitNotImplemented = 4;
constexpr int kExitInternal = 5;
constexpr int kExitNoInput = 66;     // sysexits EX_NOINPUT
constexpr int kExitCantCreate = 73;  // sysexits EX_CANTCREAT

std::atomic<bool> g_interrupted{false};

extern "C" void OnInterrupt(int) { g_interrupted.store(true); }

struct SolveArgs {
  std::string request_path;
  std::string out_path;
  std::string csv_path;
};

// Invalid UTF-8 in a handler's message must not abort the output.
std::string Dump(const nlohmann::json& j) {
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

int ExitCodeFor(const nlohmann::json& response) {
  api::PlanStatus status = api::PlanStatus::kInternal;
  if (!response.contains("status") || !response["status"].is_string() ||
      !api::FromString(response["status"].get<std::string>(), &status)) {
    return kExitInternal;
  }
  switch (status) {
    case api::PlanStatus::kOk:
      return kExitOk;
    case api::PlanStatus::kInvalidInput:
      return kExitInvalid;
    case api::PlanStatus::kNotImplemented:
      return kExitNotImplemented;
    case api::PlanStatus::kInternal:
      return kExitInternal;
    default:
      return kExitNotOk;
  }
}

// Writes text to path, or to stdout when path is empty.
bool Emit(const std::string& text, const std::string& path,
          spdlog::logger& log) {
  if (path.empty()) {
    std::cout << text << '\n' << std::flush;
    return static_cast<bool>(std::cout);
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text << '\n';
  f.close();
  if (!f) {
    log.error("cannot write '{}': {}", path, std::strerror(errno));
    return false;
  }
  return true;
}

int Run(const SolveArgs& args) {
  auto log = spdlog::get("solve");
  if (!log) log = spdlog::stderr_color_mt("solve");
  spdlog::set_default_logger(log);  // nothing may log to stdout

  std::string body;
  {
    std::ifstream in;
    std::istream* src = &std::cin;
    if (args.request_path != "-") {
      in.open(args.request_path, std::ios::binary);
      src = &in;
    }
    if (!*src) {
      const std::string why = std::strerror(errno);
      log->error("cannot read request '{}': {}", args.request_path, why);
      const auto p = api::MakeProblem(
          api::codes::kIoError,
          "cannot read request file '" + args.request_path + "': " + why,
          api::GenerateUuidV4());
      Emit(Dump(p.ToJson()), "", *log);
      return kExitNoInput;
    }
    body.assign(std::istreambuf_iterator<char>(*src),
                std::istreambuf_iterator<char>());
    if (src->bad()) {
      log->error("error while reading request '{}'", args.request_path);
      return kExitNoInput;
    }
  }

  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
  api::SolveControl control;
  control.should_cancel = [] { return g_interrupted.load(); };
  control.on_progress = [log](const api::Progress& p) {
    log->info("iteration {} objective {:.9g}", p.iteration, p.objective);
  };

  const nlohmann::json response = api::RunPlanBody(body, control);
  const int code = ExitCodeFor(response);
  const std::string status = response.value("status", "internal");
  if (code == kExitOk) {
    log->info("request {}: {}", response.value("request_id", ""), status);
  } else {
    log->error("request {}: {}: {}", response.value("request_id", ""), status,
               response.value("message", ""));
  }
  // A failure before any solve is reported as the problem itself, the
  // same body an HTTP client would get.
  const bool problem_only = response.contains("error") &&
                            response["error"].is_object() &&
                            (code == kExitInvalid || code == kExitInternal ||
                             code == kExitNotImplemented);
  const nlohmann::json& printed = problem_only ? response["error"] : response;
  if (!Emit(Dump(printed), args.out_path, *log)) return kExitCantCreate;

  if (!args.csv_path.empty() && !problem_only) {
    std::ostringstream csv;
    const std::string why = api::WriteTrajectoryCsv(
        response.value("trajectory", nlohmann::json()), csv);
    if (!why.empty()) {
      log->error("no CSV written to '{}': {}", args.csv_path, why);
      return code == kExitOk ? kExitNotOk : code;
    }
    std::ofstream f(args.csv_path, std::ios::binary | std::ios::trunc);
    f << csv.str();
    f.close();
    if (!f) {
      log->error("cannot write '{}': {}", args.csv_path, std::strerror(errno));
      return kExitCantCreate;
    }
  }
  return code;
}

}  // namespace

void RegisterSolveCommand(CLI::App& app, CommandRegistry& registry) {
  auto* sub = app.add_subcommand(
      "solve", "Run one v1 planning request in-process and print the response");
  auto args = std::make_shared<SolveArgs>();
  sub->add_option("REQUEST", args->request_path,
                  "request JSON file (proto/json/v1/plan_request.schema.json);"
                  " - reads stdin")
      ->required()
      ->type_name("FILE");
  sub->add_option("--out", args->out_path,
                  "write the response JSON to FILE instead of stdout")
      ->type_name("FILE");
  sub->add_option("--csv", args->csv_path,
                  "also write the trajectory as CSV to FILE (one row per "
                  "sample, a phase column)")
      ->type_name("FILE");
  sub->footer(
      "stdout carries only the response JSON (or, for a request rejected "
      "before solving, its RFC 9457 problem); logs go to stderr.\n"
      "Exit codes: 0 ok; 1 solved but status not ok (not_converged, deadline, "
      "cancelled, no_solution); 3 invalid request (malformed JSON, "
      "validation); 4 not implemented; 5 internal error; 66 request file "
      "unreadable; 73 output file not writable.");
  registry.Add(sub, [args] { return Run(*args); });
}

}  // namespace vertiplan::app
