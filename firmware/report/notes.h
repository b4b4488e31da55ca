// SPDX-License-Identifier: MIT
// What the report could not read: one note per problem, naming the file, the line (0 when
// the problem is the whole file) and why. Notes are shown at the top of the page and on stderr.
#pragma once

#include <string>
#include <vector>

namespace lrnav::report {

struct Note {
  std::string file;
  long line = 0;
  std::string what;
};

class Notes {
 public:
  // The same note twice (e.g. one frame missing for two logs) is kept once.
  void add(const std::string& file, long line, const std::string& what) {
    for (const Note& n : notes_)
      if (n.line == line && n.file == file && n.what == what) return;
    notes_.push_back({file, line, what});
  }
  const std::vector<Note>& all() const { return notes_; }
  bool empty() const { return notes_.empty(); }

 private:
  std::vector<Note> notes_;
};

}  // namespace lrnav::report
