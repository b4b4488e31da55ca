// SPDX-License-Identifier: MIT
// Command-line options for the lrnav subcommands. Every option is declared before parsing,
// so an unknown option, a missing value or a value out of range is reported by name.
#pragma once

#include <string>
#include <vector>

namespace lrnav::fw {

class Args {
 public:
  // usage: the text after "lrnav <command>" in the usage line, e.g. "DIR [options]".
  Args(const char* command, const char* usage);

  void option(const char* name, const char* metavar, const char* help, const char* def = nullptr);
  void flag(const char* name, const char* help);

  // Parses argv[first..argc). Prints a message naming the problem and returns false on error.
  // "--help"/"-h" prints usage and returns false with help_requested() true.
  bool parse(int argc, char** argv, int first = 2);
  bool help_requested() const { return help_; }

  bool has(const char* name) const;                  // flag set or option given
  const char* value(const char* name) const;         // given value or default, else nullptr
  // Typed getters: false (with a message naming the option) when malformed or out of range.
  bool get_double(const char* name, double lo, double hi, double& out) const;
  bool get_int(const char* name, long lo, long hi, long& out) const;
  const std::vector<std::string>& positional() const { return positional_; }
  void print_usage() const;

 private:
  struct Opt {
    std::string name, metavar, help, def, value;
    bool is_flag = false, given = false;
  };
  const Opt* find(const char* name) const;
  Opt* find(const char* name);
  std::string command_, usage_;
  std::vector<Opt> opts_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

// Strict number parsing: the whole string must be a finite number.
bool parse_double(const char* s, double& out);
bool parse_long(const char* s, long& out);

}  // namespace lrnav::fw
