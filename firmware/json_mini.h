// SPDX-License-Identifier: MIT
// A small strict JSON reader (RFC 8259 subset: no \u surrogate pairs beyond the BMP) for the
// data sets' meta.json files. No dependency; errors name the byte offset.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace lrnav::fw {

struct JsonValue {
  enum class Type { null, boolean, number, string, array, object } type = Type::null;
  bool b = false;
  double num = 0.0;
  std::string str;
  std::vector<JsonValue> arr;
  std::map<std::string, JsonValue> obj;

  const JsonValue* get(const std::string& key) const {
    if (type != Type::object) return nullptr;
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &it->second;
  }
  bool number(const std::string& key, double& out) const {
    const JsonValue* v = get(key);
    if (!v || v->type != Type::number) return false;
    out = v->num;
    return true;
  }
};

// Parses text into out; false with a message ("offset N: ...") on malformed input.
bool parse_json(const std::string& text, JsonValue& out, std::string& error);

}  // namespace lrnav::fw
