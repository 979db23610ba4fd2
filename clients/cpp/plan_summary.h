#pragma once

#include <optional>
#include <string>

#include "clients/cpp/job.h"

namespace vertiplan::client {

// The figures an operator looks at first, read from a job and its result.
// Absent figures stay nullopt (printed as "-").
struct PlanSummary {
  std::string id;
  std::string state;   // job state
  std::string status;  // result status ("ok", "deadline", ...)
  std::string message;
  std::optional<double> objective;
  std::optional<double> energy_j;    // report "energy_j" / "energy_kwh"
  std::optional<double> duration_s;  // report "duration_s", else the span of t
  std::optional<int> iterations;     // report "iterations" (number or list)
  std::optional<bool> certified;     // certificate.passed
  std::string error_code;            // result.error.code when failed
};

PlanSummary Summarise(const Job& job);

// Two aligned columns, one figure a line.
std::string FormatSummary(const PlanSummary& s);

}  // namespace vertiplan::client
