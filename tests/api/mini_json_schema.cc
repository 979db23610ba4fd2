#include "tests/api/mini_json_schema.h"

#include <cmath>
#include <regex>
#include <set>

namespace vertiplan::api::testing {

using nlohmann::json;

void MiniSchema::Add(const json& schema) {
  schemas_[schema.at("$id").get<std::string>()] = schema;
}

std::vector<std::string> MiniSchema::Check(const std::string& id,
                                           const json& instance) const {
  std::vector<std::string> out;
  const auto it = schemas_.find(id);
  if (it == schemas_.end()) return {"no schema " + id};
  CheckNode(it->second, it->second, instance, "", &out);
  return out;
}

namespace {

bool HasType(const json& v, const std::string& t) {
  if (t == "object") return v.is_object();
  if (t == "array") return v.is_array();
  if (t == "string") return v.is_string();
  if (t == "boolean") return v.is_boolean();
  if (t == "null") return v.is_null();
  if (t == "number") return v.is_number();
  if (t == "integer") {
    if (v.is_number_integer()) return true;
    if (!v.is_number_float()) return false;
    const double d = v.get<double>();
    return std::isfinite(d) && d == std::floor(d);
  }
  return false;
}

std::size_t CodePoints(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

}  // namespace

void MiniSchema::CheckNode(const json& root, const json& s, const json& v,
                           const std::string& where,
                           std::vector<std::string>* out) const {
  static const std::set<std::string> kIgnored = {
      "$schema", "$id",      "title",  "description",
      "default", "examples", "format", "$defs"};
  if (s.is_boolean()) {
    if (!s.get<bool>()) out->push_back(where + ": false schema");
    return;
  }
  for (const auto& [key, sub] : s.items()) {
    if (kIgnored.count(key)) continue;
    if (key == "type") {
      bool ok = false;
      if (sub.is_string()) {
        ok = HasType(v, sub);
      } else {
        for (const auto& t : sub) ok = ok || HasType(v, t);
      }
      if (!ok) out->push_back(where + ": type " + sub.dump());
    } else if (key == "enum") {
      bool ok = false;
      for (const auto& e : sub) ok = ok || e == v;
      if (!ok) out->push_back(where + ": enum");
    } else if (key == "const") {
      if (sub != v) out->push_back(where + ": const");
    } else if (key == "properties") {
      if (!v.is_object()) continue;
      for (const auto& [name, ps] : sub.items()) {
        if (v.contains(name)) {
          CheckNode(root, ps, v[name], where + "/" + name, out);
        }
      }
    } else if (key == "required") {
      if (!v.is_object()) continue;
      for (const auto& name : sub) {
        if (!v.contains(name.get<std::string>())) {
          out->push_back(where + ": required " + name.get<std::string>());
        }
      }
    } else if (key == "additionalProperties") {
      if (!v.is_object()) continue;
      const json props = s.value("properties", json::object());
      for (const auto& [name, value] : v.items()) {
        if (props.contains(name)) continue;
        CheckNode(root, sub, value, where + "/" + name, out);
      }
    } else if (key == "items") {
      if (!v.is_array()) continue;
      for (std::size_t i = 0; i < v.size(); ++i) {
        CheckNode(root, sub, v[i], where + "/" + std::to_string(i), out);
      }
    } else if (key == "minimum" || key == "maximum" ||
               key == "exclusiveMinimum" || key == "exclusiveMaximum") {
      if (!v.is_number()) continue;
      const double x = v.get<double>();
      const double b = sub.get<double>();
      const bool ok = key == "minimum"            ? x >= b
                      : key == "maximum"          ? x <= b
                      : key == "exclusiveMinimum" ? x > b
                                                  : x < b;
      if (!ok) out->push_back(where + ": " + key);
    } else if (key == "minLength" || key == "maxLength") {
      if (!v.is_string()) continue;
      const std::size_t n = CodePoints(v.get<std::string>());
      const auto b = sub.get<std::size_t>();
      if (key == "minLength" ? n < b : n > b) {
        out->push_back(where + ": " + key);
      }
    } else if (key == "pattern") {
      if (!v.is_string()) continue;
      const std::regex re(sub.get<std::string>(), std::regex::ECMAScript);
      if (!std::regex_search(v.get<std::string>(), re)) {
        out->push_back(where + ": pattern " + sub.get<std::string>());
      }
    } else if (key == "not") {
      std::vector<std::string> inner;
      CheckNode(root, sub, v, where, &inner);
      if (inner.empty()) out->push_back(where + ": not");
    } else if (key == "allOf") {
      for (const auto& part : sub) CheckNode(root, part, v, where, out);
    } else if (key == "anyOf" || key == "oneOf") {
      int passing = 0;
      for (const auto& part : sub) {
        std::vector<std::string> inner;
        CheckNode(root, part, v, where, &inner);
        passing += inner.empty();
      }
      if (key == "anyOf" ? passing == 0 : passing != 1) {
        out->push_back(where + ": " + key);
      }
    } else if (key == "$ref") {
      const std::string ref = sub.get<std::string>();
      const auto hash = ref.find('#');
      const std::string doc = ref.substr(0, hash);
      const json* target = &root;
      if (!doc.empty()) {
        const auto it = schemas_.find(doc);
        if (it == schemas_.end()) {
          out->push_back(where + ": unresolved $ref " + ref);
          continue;
        }
        target = &it->second;
      }
      const json* node = target;
      if (hash != std::string::npos && hash + 1 < ref.size()) {
        node = &target->at(json::json_pointer(ref.substr(hash + 1)));
      }
      CheckNode(*target, *node, v, where, out);
    } else {
      out->push_back(where + ": unsupported schema keyword " + key);
    }
  }
}

}  // namespace vertiplan::api::testing
