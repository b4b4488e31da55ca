// SPDX-License-Identifier: MIT
#include "firmware/report/json.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

namespace lrnav::report {
namespace {

class Parser {
 public:
  explicit Parser(std::string_view t) : t_(t) {}

  bool value(Json& out, int depth) {
    ws();
    if (depth > 64) return fail("nesting deeper than 64");
    if (p_ >= t_.size()) return fail("unexpected end of input");
    const char c = t_[p_];
    if (c == '{') return object(out, depth);
    if (c == '[') return array(out, depth);
    if (c == '"') {
      out.type = Json::Type::string;
      return string(out.str);
    }
    if (word("true")) {
      out.type = Json::Type::boolean;
      out.b = true;
      return true;
    }
    if (word("false")) {
      out.type = Json::Type::boolean;
      return true;
    }
    if (word("null")) return true;
    return number(out);
  }

  bool done() {
    ws();
    return p_ >= t_.size() || fail("text after the JSON value");
  }
  const std::string& error() const { return err_; }

 private:
  void ws() {
    while (p_ < t_.size() && (t_[p_] == ' ' || t_[p_] == '\t' || t_[p_] == '\r' || t_[p_] == '\n')) {
      if (t_[p_] == '\n') ++line_;
      ++p_;
    }
  }
  bool fail(const std::string& what) {
    if (err_.empty()) err_ = "line " + std::to_string(line_) + ": " + what;
    return false;
  }
  bool word(std::string_view w) {
    if (t_.substr(p_, w.size()) != w) return false;
    p_ += w.size();
    return true;
  }
  bool number(Json& out) {
    const size_t start = p_;
    while (p_ < t_.size() && (std::isdigit(static_cast<unsigned char>(t_[p_])) || t_[p_] == '-' || t_[p_] == '+' ||
                              t_[p_] == '.' || t_[p_] == 'e' || t_[p_] == 'E'))
      ++p_;
    if (p_ == start || p_ - start > 64) return fail("expected a value");
    const std::string s(t_.substr(start, p_ - start));
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size() || !std::isfinite(v)) return fail("'" + s + "' is not a number");
    out.type = Json::Type::number;
    out.num = v;
    return true;
  }
  bool string(std::string& out) {
    ++p_;  // opening quote
    while (p_ < t_.size()) {
      const char c = t_[p_++];
      if (c == '"') return true;
      if (c == '\n') return fail("newline inside a string");
      if (c != '\\') {
        out.push_back(c);
        continue;
      }
      if (p_ >= t_.size()) break;
      const char e = t_[p_++];
      switch (e) {
        case 'n': out.push_back('\n'); break;
        case 't': out.push_back('\t'); break;
        case 'r': out.push_back('\r'); break;
        case 'b': out.push_back('\b'); break;
        case 'f': out.push_back('\f'); break;
        case 'u': {
          if (p_ + 4 > t_.size()) return fail("short \\u escape");
          const unsigned long cp = std::strtoul(std::string(t_.substr(p_, 4)).c_str(), nullptr, 16);
          p_ += 4;
          if (cp < 0x80) {
            out.push_back(static_cast<char>(cp));
          } else if (cp < 0x800) {
            out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
            out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
          } else {
            out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
            out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
            out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
          }
          break;
        }
        default: out.push_back(e);
      }
    }
    return fail("unterminated string");
  }
  bool array(Json& out, int depth) {
    out.type = Json::Type::array;
    ++p_;
    ws();
    if (p_ < t_.size() && t_[p_] == ']') {
      ++p_;
      return true;
    }
    for (;;) {
      Json v;
      if (!value(v, depth + 1)) return false;
      out.items.push_back(std::move(v));
      ws();
      if (p_ < t_.size() && t_[p_] == ',') {
        ++p_;
        continue;
      }
      if (p_ < t_.size() && t_[p_] == ']') {
        ++p_;
        return true;
      }
      return fail("expected ',' or ']'");
    }
  }
  bool object(Json& out, int depth) {
    out.type = Json::Type::object;
    ++p_;
    ws();
    if (p_ < t_.size() && t_[p_] == '}') {
      ++p_;
      return true;
    }
    for (;;) {
      ws();
      if (p_ >= t_.size() || t_[p_] != '"') return fail("expected a member name in quotes");
      std::string key;
      if (!string(key)) return false;
      ws();
      if (p_ >= t_.size() || t_[p_] != ':') return fail("expected ':' after \"" + key + "\"");
      ++p_;
      Json v;
      if (!value(v, depth + 1)) return false;
      out.members.emplace_back(std::move(key), std::move(v));
      ws();
      if (p_ < t_.size() && t_[p_] == ',') {
        ++p_;
        continue;
      }
      if (p_ < t_.size() && t_[p_] == '}') {
        ++p_;
        return true;
      }
      return fail("expected ',' or '}'");
    }
  }

  std::string_view t_;
  size_t p_ = 0;
  long line_ = 1;
  std::string err_;
};

}  // namespace

const Json* Json::find(std::string_view key) const {
  for (const auto& m : members)
    if (m.first == key) return &m.second;
  return nullptr;
}

bool parse_json(std::string_view text, Json& out, std::string& error) {
  Parser p(text);
  out = Json{};
  if (!p.value(out, 0) || !p.done()) {
    error = p.error();
    return false;
  }
  return true;
}

}  // namespace lrnav::report
