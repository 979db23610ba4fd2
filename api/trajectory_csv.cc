#include "api/trajectory_csv.h"

#include <cstdio>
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

// Width of an array of equal-length numeric rows, or nullopt.
std::optional<std::size_t> RowWidth(const json& v) {
  if (!v.is_array() || v.empty()) return std::nullopt;
  const std::size_t w = NumericArray(v.front()) ? v.front().size() : 0;
  if (w == 0) return std::nullopt;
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
    if (RowWidth(v)) return v.size();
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

struct Column {
  std::string member;
  std::optional<std::size_t> index;  // set for a row-array member
  std::string header() const {
    return index ? member + "[" + std::to_string(*index) + "]" : member;
  }
};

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

  std::vector<Column> columns;
  std::map<std::string, std::size_t> seen;  // header -> column
  for (const json* p : phases) {
    const std::size_t n = SampleCount(*p);
    for (const auto& [k, v] : p->items()) {
      if (v.size() != n) continue;
      if (NumericArray(v)) {
        if (seen.emplace(k, columns.size()).second) columns.push_back({k, {}});
      } else if (auto w = RowWidth(v)) {
        for (std::size_t i = 0; i < *w; ++i) {
          Column c{k, i};
          if (seen.emplace(c.header(), columns.size()).second) {
            columns.push_back(c);
          }
        }
      }
    }
  }
  if (columns.empty()) return "trajectory has no numeric sample arrays";

  out << "phase";
  for (const auto& c : columns) out << ',' << Quote(c.header());
  out << '\n';
  for (std::size_t pi = 0; pi < phases.size(); ++pi) {
    const json& p = *phases[pi];
    const std::size_t n = SampleCount(p);
    const std::string name = p.contains("name") && p["name"].is_string()
                                 ? p["name"].get<std::string>()
                                 : std::to_string(pi);
    for (std::size_t row = 0; row < n; ++row) {
      out << Quote(name);
      for (const auto& c : columns) {
        out << ',';
        auto it = p.find(c.member);
        if (it == p.end() || it->size() != n) continue;
        const json& cell = (*it)[row];
        if (c.index) {
          if (cell.is_array() && *c.index < cell.size() &&
              cell[*c.index].is_number()) {
            out << Cell(cell[*c.index]);
          }
        } else if (cell.is_number()) {
          out << Cell(cell);
        }
      }
      out << '\n';
    }
  }
  return "";
}

}  // namespace vertiplan::api
