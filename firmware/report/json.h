// SPDX-License-Identifier: MIT
// A small JSON reader for the sim summary (`lrnav sim --json`) and meta.json: objects,
// arrays, strings, numbers, true/false/null, nesting at most 64 deep. Errors name the
// line and what was expected.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lrnav::report {

struct Json {
  enum class Type { null, boolean, number, string, array, object };
  Type type = Type::null;
  bool b = false;
  double num = 0;
  std::string str;
  std::vector<Json> items;                            // array
  std::vector<std::pair<std::string, Json>> members;  // object, in file order

  const Json* find(std::string_view key) const;  // object member or nullptr
  bool is_number() const { return type == Type::number; }
};

// False with `error` ("line N: ...") when the text is not one JSON value.
bool parse_json(std::string_view text, Json& out, std::string& error);

}  // namespace lrnav::report
