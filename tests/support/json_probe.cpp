// SPDX-License-Identifier: MIT
#include "tests/support/json_probe.h"

#include <cmath>
#include <cstdlib>

namespace lrnav::test {

double json_number(const std::string& j, const std::string& scope, const std::string& key) {
  size_t at = scope.empty() ? 0 : j.find("\"" + scope + "\"");
  if (at == std::string::npos) return NAN;
  at = j.find("\"" + key + "\"", at);
  if (at == std::string::npos) return NAN;
  at = j.find(':', at);
  if (at == std::string::npos) return NAN;
  return std::strtod(j.c_str() + at + 1, nullptr);
}

std::string json_string(const std::string& j, const std::string& key) {
  size_t at = j.find("\"" + key + "\":");
  if (at == std::string::npos) return "";
  at = j.find('"', j.find(':', at));
  if (at == std::string::npos) return "";
  ++at;
  const size_t end = j.find('"', at);
  return end == std::string::npos ? "" : j.substr(at, end - at);
}

bool json_has_key(const std::string& j, const std::string& key) { return j.find("\"" + key + "\":") != std::string::npos; }

}  // namespace lrnav::test
