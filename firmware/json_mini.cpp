// SPDX-License-Identifier: MIT
#include "firmware/json_mini.h"

#include <cmath>
#include <cstdlib>

namespace lrnav::fw {

namespace {

class Parser {
 public:
  Parser(const std::string& t, std::string& e) : s_(t), err_(e) {}

  bool document(JsonValue& v) {
    ws();
    if (!value(v, 0)) return false;
    ws();
    if (i_ != s_.size()) return fail("trailing characters after the JSON value");
    return true;
  }

 private:
  bool fail(const char* what) {
    err_ = "offset " + std::to_string(i_) + ": " + what;
    return false;
  }
  void ws() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\n' || s_[i_] == '\r')) ++i_;
  }
  bool lit(const char* word) {
    size_t k = 0;
    while (word[k]) {
      if (i_ + k >= s_.size() || s_[i_ + k] != word[k]) return false;
      ++k;
    }
    i_ += k;
    return true;
  }
  bool value(JsonValue& v, int depth) {
    if (depth > 64) return fail("nesting too deep");
    if (i_ >= s_.size()) return fail("unexpected end of input");
    const char c = s_[i_];
    if (c == '{') return object(v, depth);
    if (c == '[') return array(v, depth);
    if (c == '"') { v.type = JsonValue::Type::string; return string(v.str); }
    if (c == 't') { if (!lit("true")) return fail("bad literal"); v.type = JsonValue::Type::boolean; v.b = true; return true; }
    if (c == 'f') { if (!lit("false")) return fail("bad literal"); v.type = JsonValue::Type::boolean; v.b = false; return true; }
    if (c == 'n') { if (!lit("null")) return fail("bad literal"); v.type = JsonValue::Type::null; return true; }
    if (c == '-' || (c >= '0' && c <= '9')) return number(v);
    return fail("unexpected character");
  }
  bool number(JsonValue& v) {
    const size_t start = i_;
    if (s_[i_] == '-') ++i_;
    auto digits = [&] { size_t n = 0; while (i_ < s_.size() && s_[i_] >= '0' && s_[i_] <= '9') { ++i_; ++n; } return n; };
    if (digits() == 0) return fail("bad number");
    if (i_ < s_.size() && s_[i_] == '.') { ++i_; if (digits() == 0) return fail("bad number"); }
    if (i_ < s_.size() && (s_[i_] == 'e' || s_[i_] == 'E')) {
      ++i_;
      if (i_ < s_.size() && (s_[i_] == '+' || s_[i_] == '-')) ++i_;
      if (digits() == 0) return fail("bad number");
    }
    const std::string tok = s_.substr(start, i_ - start);
    v.type = JsonValue::Type::number;
    v.num = std::strtod(tok.c_str(), nullptr);
    if (!std::isfinite(v.num)) return fail("number out of range");
    return true;
  }
  bool string(std::string& out) {
    ++i_;  // opening quote
    out.clear();
    while (i_ < s_.size()) {
      const char c = s_[i_++];
      if (c == '"') return true;
      if (static_cast<unsigned char>(c) < 0x20) return fail("control character in string");
      if (c != '\\') { out += c; continue; }
      if (i_ >= s_.size()) break;
      const char e = s_[i_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          if (i_ + 4 > s_.size()) return fail("bad \\u escape");
          unsigned cp = 0;
          for (int k = 0; k < 4; ++k) {
            const char h = s_[i_++];
            cp <<= 4;
            if (h >= '0' && h <= '9') cp |= static_cast<unsigned>(h - '0');
            else if (h >= 'a' && h <= 'f') cp |= static_cast<unsigned>(h - 'a' + 10);
            else if (h >= 'A' && h <= 'F') cp |= static_cast<unsigned>(h - 'A' + 10);
            else return fail("bad \\u escape");
          }
          if (cp < 0x80) out += static_cast<char>(cp);
          else if (cp < 0x800) { out += static_cast<char>(0xC0 | (cp >> 6)); out += static_cast<char>(0x80 | (cp & 0x3F)); }
          else { out += static_cast<char>(0xE0 | (cp >> 12)); out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F)); out += static_cast<char>(0x80 | (cp & 0x3F)); }
          break;
        }
        default: return fail("bad escape in string");
      }
    }
    return fail("unterminated string");
  }
  bool array(JsonValue& v, int depth) {
    ++i_;
    v.type = JsonValue::Type::array;
    ws();
    if (i_ < s_.size() && s_[i_] == ']') { ++i_; return true; }
    for (;;) {
      ws();
      v.arr.emplace_back();
      if (!value(v.arr.back(), depth + 1)) return false;
      ws();
      if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
      if (i_ < s_.size() && s_[i_] == ']') { ++i_; return true; }
      return fail("expected ',' or ']'");
    }
  }
  bool object(JsonValue& v, int depth) {
    ++i_;
    v.type = JsonValue::Type::object;
    ws();
    if (i_ < s_.size() && s_[i_] == '}') { ++i_; return true; }
    for (;;) {
      ws();
      if (i_ >= s_.size() || s_[i_] != '"') return fail("expected a string key");
      std::string key;
      if (!string(key)) return false;
      ws();
      if (i_ >= s_.size() || s_[i_] != ':') return fail("expected ':'");
      ++i_;
      ws();
      JsonValue child;
      if (!value(child, depth + 1)) return false;
      v.obj[key] = std::move(child);
      ws();
      if (i_ < s_.size() && s_[i_] == ',') { ++i_; continue; }
      if (i_ < s_.size() && s_[i_] == '}') { ++i_; return true; }
      return fail("expected ',' or '}'");
    }
  }

  const std::string& s_;
  std::string& err_;
  size_t i_ = 0;
};

}  // namespace

bool parse_json(const std::string& text, JsonValue& out, std::string& error) {
  out = JsonValue{};
  Parser p(text, error);
  return p.document(out);
}

}  // namespace lrnav::fw
