// SPDX-License-Identifier: MIT
#include "firmware/args.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace lrnav::fw {

Args::Args(const char* command, const char* usage) : command_(command), usage_(usage) {}

void Args::option(const char* name, const char* metavar, const char* help, const char* def) {
  Opt o;
  o.name = name;
  o.metavar = metavar;
  o.help = help;
  if (def) o.def = def;
  opts_.push_back(o);
}

void Args::flag(const char* name, const char* help) {
  Opt o;
  o.name = name;
  o.help = help;
  o.is_flag = true;
  opts_.push_back(o);
}

const Args::Opt* Args::find(const char* name) const {
  for (const Opt& o : opts_) if (o.name == name) return &o;
  return nullptr;
}
Args::Opt* Args::find(const char* name) {
  for (Opt& o : opts_) if (o.name == name) return &o;
  return nullptr;
}

bool Args::parse(int argc, char** argv, int first) {
  for (int i = first; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      help_ = true;
      print_usage();
      return false;
    }
    if (a.size() > 2 && a.compare(0, 2, "--") == 0) {
      std::string name = a, val;
      bool inline_val = false;
      if (auto eq = a.find('='); eq != std::string::npos) {
        name = a.substr(0, eq);
        val = a.substr(eq + 1);
        inline_val = true;
      }
      Opt* o = find(name.c_str());
      if (!o) {
        std::fprintf(stderr, "lrnav %s: unknown option '%s' (see 'lrnav %s --help')\n", command_.c_str(),
                     name.c_str(), command_.c_str());
        return false;
      }
      if (o->is_flag) {
        if (inline_val) {
          std::fprintf(stderr, "lrnav %s: option '%s' takes no value\n", command_.c_str(), name.c_str());
          return false;
        }
        o->given = true;
        continue;
      }
      if (!inline_val) {
        if (i + 1 >= argc) {
          std::fprintf(stderr, "lrnav %s: option '%s' needs a value (%s)\n", command_.c_str(), name.c_str(),
                       o->metavar.c_str());
          return false;
        }
        val = argv[++i];
      }
      o->given = true;
      o->value = val;
      continue;
    }
    positional_.push_back(a);
  }
  return true;
}

bool Args::has(const char* name) const {
  const Opt* o = find(name);
  return o && o->given;
}

const char* Args::value(const char* name) const {
  const Opt* o = find(name);
  if (!o) return nullptr;
  if (o->given) return o->value.c_str();
  if (!o->def.empty()) return o->def.c_str();
  return nullptr;
}

bool parse_double(const char* s, double& out) {
  if (!s || !*s) return false;
  char* end = nullptr;
  errno = 0;
  double v = std::strtod(s, &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool parse_long(const char* s, long& out) {
  if (!s || !*s) return false;
  char* end = nullptr;
  errno = 0;
  long v = std::strtol(s, &end, 10);
  if (errno != 0 || *end != '\0') return false;
  out = v;
  return true;
}

bool Args::get_double(const char* name, double lo, double hi, double& out) const {
  const char* v = value(name);
  if (!v) {
    std::fprintf(stderr, "lrnav %s: option '%s' is required\n", command_.c_str(), name);
    return false;
  }
  double d;
  if (!parse_double(v, d) || d < lo || d > hi) {
    std::fprintf(stderr, "lrnav %s: option '%s': '%s' is not a number in [%g, %g]\n", command_.c_str(), name, v,
                 lo, hi);
    return false;
  }
  out = d;
  return true;
}

bool Args::get_int(const char* name, long lo, long hi, long& out) const {
  const char* v = value(name);
  if (!v) {
    std::fprintf(stderr, "lrnav %s: option '%s' is required\n", command_.c_str(), name);
    return false;
  }
  long d;
  if (!parse_long(v, d) || d < lo || d > hi) {
    std::fprintf(stderr, "lrnav %s: option '%s': '%s' is not a whole number in [%ld, %ld]\n", command_.c_str(),
                 name, v, lo, hi);
    return false;
  }
  out = d;
  return true;
}

void Args::print_usage() const {
  std::fprintf(stderr, "usage: lrnav %s %s\n", command_.c_str(), usage_.c_str());
  for (const Opt& o : opts_) {
    std::string left = o.name + (o.is_flag ? "" : " " + o.metavar);
    std::fprintf(stderr, "  %-24s %s", left.c_str(), o.help.c_str());
    if (!o.def.empty()) std::fprintf(stderr, " (default %s)", o.def.c_str());
    std::fprintf(stderr, "\n");
  }
}

}  // namespace lrnav::fw
