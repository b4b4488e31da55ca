// SPDX-License-Identifier: MIT
// Reading single values out of the JSON that lrnav's commands print, without a JSON library:
// enough for the CLI tests' checks of keys and numbers (the output's full structure is checked
// where it matters by the commands' own contract tests).
#pragma once

#include <string>

namespace lrnav::test {

// The number after "key": at or after the first occurrence of "scope" (or from the start when
// scope is empty); NaN when either is missing.
double json_number(const std::string& j, const std::string& scope, const std::string& key);

// The string value of "key" (its first occurrence); empty when missing.
std::string json_string(const std::string& j, const std::string& key);

// Whether "key": occurs.
bool json_has_key(const std::string& j, const std::string& key);

}  // namespace lrnav::test
