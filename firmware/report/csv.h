// SPDX-License-Identifier: MIT
// A small CSV reader for the logs lrnav writes: comma-separated, optional double quotes,
// CR/LF tolerant. Columns are found by name, so extra columns are ignored and optional ones
// may be missing. A file may hold several tables (logs concatenated, or a log restarted
// mid-file): a line that looks like a header (its first cell is a non-numeric name that
// begins a known header, see is_header_line) starts a new table. Rows whose cell count
// differs from the header's are skipped with a note naming the line.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "firmware/report/notes.h"

namespace lrnav::report {

struct Table {
  long header_line = 0;  // 1-based line of the header in the file
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<long> row_line;  // 1-based source line of each row

  int col(std::string_view name) const;  // -1 when absent
  bool has(std::string_view name) const { return col(name) >= 0; }
  size_t size() const { return rows.size(); }
  // The cell, or an empty string when the column is absent.
  const std::string& cell(size_t row, int col) const;
};

// Splits one CSV line into cells (quotes honoured, "" inside quotes is a quote).
std::vector<std::string> split_csv_line(std::string_view line);

// Parses a whole cell as a finite number. Empty -> false (a missing value, not an error).
bool parse_number(std::string_view cell, double& out);

// A line is a header when none of its cells is a number and its first cell is a name.
bool is_header_line(const std::vector<std::string>& cells);

// Reads the text of one file (name used in notes) into tables. Problems become notes.
std::vector<Table> parse_csv(std::string_view text, const std::string& name, Notes& notes);

// The numeric values of a column, NaN where empty or absent. Cells that are not numbers
// become NaN with a note (at most a few per column, then a count).
std::vector<double> numeric_column(const Table& t, std::string_view name, const std::string& file, Notes& notes);

}  // namespace lrnav::report
