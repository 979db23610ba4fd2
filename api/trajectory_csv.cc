#include "api/trajectory_csv.h"

#include <cstdio>
#include <functional>
#include <map>
#include <optional>
#include <vector>

namespace vertiplan::api {
namespace {

using nlohmann::json;

bool NumericArray(const json& v) {
  if (!v.is_array() || v.empty()) return false;
  for (const auto& x : v) {
    if (!x.is_number()) return false;
  }
  return true;
}

// Length shared by every inner numeric array, or nullopt.
std::optional<std::size_t> InnerLength(const json& v) {
  if (!v.is_array() || v.empty() || !NumericArray(v.front())) {
    return std::nullopt;
  }
  const std::size_t w = v.front().size();
  for (const auto& row : v) {
    if (!NumericArray(row) || row.size() != w) return std::nullopt;
  }
  return w;
}

std::size_t SampleCount(const json& phase) {
  if (auto it = phase.find("t"); it != phase.end() && NumericArray(*it)) {
    return it->size();
  }
  for (const auto& [k, v] : phase.items()) {
    if (NumericArray(v)) return v.size();
  }
  for (const auto& [k, v] : phase.items()) {
    if (InnerLength(v)) return v.size();
  }
  return 0;
}

std::string Cell(const json& x) {
  if (x.is_number_integer() || x.is_number_unsigned()) return x.dump();
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", x.get<double>());
  return buf;
}

std::string Quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// One CSV column of one phase: how to read sample `row`.
using Reader = std::function<const json*(std::size_t row)>;

// Flattens a phase into header -> reader, in key order.
void Collect(const json& obj, const std::string& prefix, std::size_t n,
             std::vector<std::pair<std::string, Reader>>* out) {
  for (const auto& [k, v] : obj.items()) {
    const std::string name = prefix.empty() ? k : prefix + "." + k;
    const json* member = &v;
    if (v.is_object()) {
      Collect(v, name, n, out);
    } else if (NumericArray(v) && v.size() == n) {
      out->push_back({name, [member](std::size_t r) { return &(*member)[r]; }});
    } else if (auto w = InnerLength(v)) {
      if (v.size() == n) {  // one row per sample
        for (std::size_t i = 0; i < *w; ++i) {
          out->push_back(
              {name + "[" + std::to_string(i) + "]",
               [member, i](std::size_t r) { return &(*member)[r][i]; }});
        }
      } else if (*w == n) {  // one array per component
        for (std::size_t i = 0; i < v.size(); ++i) {
          out->push_back(
              {name + "[" + std::to_string(i) + "]",
               [member, i](std::size_t r) { return &(*member)[i][r]; }});
        }
      }
    }
  }
}

}  // namespace

std::string WriteTrajectoryCsv(const json& trajectory, std::ostream& out) {
  std::vector<const json*> phases;
  if (trajectory.is_object() && trajectory.contains("phases") &&
      trajectory["phases"].is_array()) {
    for (const auto& p : trajectory["phases"]) {
      if (p.is_object()) phases.push_back(&p);
    }
  } else if (trajectory.is_object()) {
    phases.push_back(&trajectory);
  }
  if (phases.empty()) return "trajectory has no phases";

  std::vector<std::string> headers;
  std::map<std::string, std::size_t> column_of;
  std::vector<std::map<std::size_t, Reader>> readers(phases.size());
  std::vector<std::size_t> counts(phases.size());
  for (std::size_t pi = 0; pi < phases.size(); ++pi) {
    counts[pi] = SampleCount(*phases[pi]);
    std::vector<std::pair<std::string, Reader>> cols;
    Collect(*phases[pi], "", counts[pi], &cols);
    for (auto& [h, r] : cols) {
      auto [it, inserted] = column_of.emplace(h, headers.size());
      if (inserted) headers.push_back(h);
      readers[pi][it->second] = std::move(r);
    }
  }
  if (headers.empty()) return "trajectory has no numeric sample arrays";

  out << "phase";
  for (const auto& h : headers) out << ',' << Quote(h);
  out << '\n';
  for (std::size_t pi = 0; pi < phases.size(); ++pi) {
    const json& p = *phases[pi];
    const std::string name = p.contains("name") && p["name"].is_string()
                                 ? p["name"].get<std::string>()
                                 : std::to_string(pi);
    for (std::size_t row = 0; row < counts[pi]; ++row) {
      out << Quote(name);
      for (std::size_t c = 0; c < headers.size(); ++c) {
        out << ',';
        const auto it = readers[pi].find(c);
        if (it != readers[pi].end()) out << Cell(*it->second(row));
      }
      out << '\n';
    }
  }
  return "";
}

}  // namespace vertiplan::api
