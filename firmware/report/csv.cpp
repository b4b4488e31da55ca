// SPDX-License-Identifier: MIT
#include "firmware/report/csv.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace lrnav::report {

int Table::col(std::string_view name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

const std::string& Table::cell(size_t row, int c) const {
  static const std::string kEmpty;
  if (c < 0 || row >= rows.size()) return kEmpty;
  const auto& r = rows[row];
  return static_cast<size_t>(c) < r.size() ? r[static_cast<size_t>(c)] : kEmpty;
}

std::vector<std::string> split_csv_line(std::string_view line) {
  std::vector<std::string> cells;
  std::string cur;
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          cur.push_back('"');
          ++i;
        } else {
          quoted = false;
        }
      } else {
        cur.push_back(c);
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  cells.push_back(cur);
  return cells;
}

bool parse_number(std::string_view cell, double& out) {
  while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
  while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t')) cell.remove_suffix(1);
  if (cell.empty() || cell.size() > 64) return false;
  std::string s(cell);
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (errno == ERANGE || end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  out = v;
  return true;
}

bool is_header_line(const std::vector<std::string>& cells) {
  if (cells.size() < 2) return false;
  for (const std::string& c : cells) {
    double d;
    if (parse_number(c, d)) return false;
  }
  const std::string& f = cells.front();
  if (f.empty()) return false;
  for (char ch : f)
    if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_'))
      return false;
  return !(f[0] >= '0' && f[0] <= '9');
}

std::vector<Table> parse_csv(std::string_view text, const std::string& name, Notes& notes) {
  std::vector<Table> tables;
  long line_no = 0;
  size_t pos = 0;
  int skipped_notes = 0;
  long skipped_more = 0;
  while (pos < text.size()) {
    size_t nl = text.find('\n', pos);
    const bool last_unterminated = nl == std::string_view::npos;
    if (last_unterminated) nl = text.size();
    std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    if (line.find('\0') != std::string_view::npos) {
      notes.add(name, line_no, "binary data in a text log; line skipped");
      continue;
    }
    std::vector<std::string> cells = split_csv_line(line);
    if (is_header_line(cells)) {
      if (!tables.empty())
        notes.add(name, line_no, "a new header starts here: the rows after it are read as another log");
      Table t;
      t.header_line = line_no;
      t.header = std::move(cells);
      tables.push_back(std::move(t));
      continue;
    }
    if (tables.empty()) {
      notes.add(name, line_no, "a row before any header line; skipped");
      continue;
    }
    Table& t = tables.back();
    if (cells.size() != t.header.size()) {
      if (skipped_notes < 5) {
        ++skipped_notes;
        notes.add(name, line_no,
                  std::to_string(cells.size()) + (cells.size() == 1 ? " cell" : " cells") + " where the header (line " +
                      std::to_string(t.header_line) +
                      ") has " + std::to_string(t.header.size()) +
                      (last_unterminated && cells.size() < t.header.size() ? ": truncated last row; skipped"
                                                                           : "; row skipped"));
      } else {
        ++skipped_more;
      }
      continue;
    }
    t.rows.push_back(std::move(cells));
    t.row_line.push_back(line_no);
  }
  if (skipped_more > 0)
    notes.add(name, 0, std::to_string(skipped_more) + " more rows with the wrong number of cells were skipped");
  return tables;
}

std::vector<double> numeric_column(const Table& t, std::string_view col_name, const std::string& file, Notes& notes) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> out(t.size(), nan);
  const int c = t.col(col_name);
  if (c < 0) return out;
  int bad = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    const std::string& s = t.cell(i, c);
    if (s.empty()) continue;
    double v;
    if (parse_number(s, v)) {
      out[i] = v;
    } else {
      if (bad < 3)
        notes.add(file, t.row_line[i],
                  "column '" + std::string(col_name) + "': '" + s.substr(0, 24) + "' is not a finite number");
      ++bad;
    }
  }
  if (bad > 3)
    notes.add(file, 0, "column '" + std::string(col_name) + "': " + std::to_string(bad - 3) + " more cells were not numbers");
  return out;
}

}  // namespace lrnav::report
