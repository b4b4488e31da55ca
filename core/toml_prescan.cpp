// SPDX-License-Identifier: MIT
#include "core/toml_prescan.h"

namespace lrnav {

namespace {
enum class Ctx { bare, comment, basic, literal, ml_basic, ml_literal };

bool three(const char* s, size_t n, size_t i, char q) { return i + 2 < n && s[i] == q && s[i + 1] == q && s[i + 2] == q; }
bool string_may_start(char prev) {
  return prev == '\n' || prev == '=' || prev == '[' || prev == ',' || prev == '{' || prev == '.';
}
}  // namespace

bool toml_prescan(const char* s, size_t n, TomlPrescan& out) {
  out = TomlPrescan{};
  Ctx ctx = Ctx::bare;
  int line = 1;
  // The last character outside strings and comments on this line that was not a space or a
  // tab ('\n' at the start of a line). A quote opens a string only where TOML allows one to
  // start: a key at the start of a line or after '.', a value after '=', in an array after
  // '[' or ',', in an inline table after '{' or ','. Anywhere else (after "--", after a
  // closed string) toml++ reports an error, but its error path first classifies the next
  // code point with the same faulty table (fuzz_config, fuzz_world: "b=--\"\xef\xbb\x9f"),
  // so such a quote does not protect what follows.
  char prev = '\n';
  for (size_t i = 0; i < n; ++i) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      prev = '\n';
      // A newline ends a comment and (invalidly, toml++ reports it) a one-line string.
      if (ctx == Ctx::comment || ctx == Ctx::basic || ctx == Ctx::literal) ctx = Ctx::bare;
      continue;
    }
    switch (ctx) {
      case Ctx::bare:
        if (static_cast<unsigned char>(c) >= 0x80) {
          out.line = line;
          out.offset = i;
          return false;
        }
        // A stray quote (where no string may start) falls through to the last branch: toml++
        // rejects the line, and what follows it is not a string.
        if (c == '#') {
          ctx = Ctx::comment;
        } else if (string_may_start(prev) && three(s, n, i, '"')) {
          ctx = Ctx::ml_basic;
          i += 2;
        } else if (string_may_start(prev) && three(s, n, i, '\'')) {
          ctx = Ctx::ml_literal;
          i += 2;
        } else if (string_may_start(prev) && c == '"') {
          ctx = Ctx::basic;
        } else if (string_may_start(prev) && c == '\'') {
          ctx = Ctx::literal;
        } else if (c != ' ' && c != '\t') {
          prev = c;
        }
        break;
      case Ctx::comment: break;
      case Ctx::basic:
        if (c == '\\' && i + 1 < n && s[i + 1] != '\n') ++i;  // an escaped character
        else if (c == '"') { ctx = Ctx::bare; prev = c; }
        break;
      case Ctx::literal:
        if (c == '\'') { ctx = Ctx::bare; prev = c; }
        break;
      case Ctx::ml_basic:
        if (c == '\\' && i + 1 < n && s[i + 1] != '\n') ++i;
        else if (three(s, n, i, '"')) { ctx = Ctx::bare; prev = c; i += 2; }
        break;
      case Ctx::ml_literal:
        if (three(s, n, i, '\'')) { ctx = Ctx::bare; prev = c; i += 2; }
        break;
    }
  }
  return true;
}

}  // namespace lrnav
