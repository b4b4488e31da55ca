// SPDX-License-Identifier: MIT
// The logs the report reads, recognised by their header (CSV) or magic (binary), columns
// looked up by name: `lrnav replay` CSV, `lrnav sim --log` CSV, the flight recorder (binary
// ring file or `lrnav log` CSV), a render set's truth.csv, a sim `--json` summary and a
// world TOML file. Everything that cannot be read becomes a Note; what can be read is kept.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "firmware/report/csv.h"
#include "firmware/report/json.h"
#include "firmware/report/notes.h"
#include "firmware/report/svg.h"

namespace lrnav::report {

enum class LogKind { replay, sim, flight, truth, summary, world, unknown };
const char* kind_name(LogKind k);

// Which kind of log a CSV header is (unknown when none matches).
LogKind classify_header(const std::vector<std::string>& header);

// A table's columns by name: every column as numbers (NaN where empty or not a number)
// and as text.
struct Columns {
  std::string file;
  long first_line = 0;  // header line in the file
  size_t n = 0;
  std::map<std::string, std::vector<double>> num;
  std::map<std::string, std::vector<std::string>> text;
  std::vector<long> line;  // source line of each row (0 for binary records)

  bool has(const std::string& name) const { return num.count(name) != 0; }
  const std::vector<double>* get(const std::string& name) const;
  double at(const std::string& name, size_t i) const;  // NaN when absent
  std::string str(const std::string& name, size_t i) const;
};

// Columns of a table; cells of `numeric` columns that are not numbers are noted.
Columns to_columns(const Table& t, const std::string& file, const std::vector<std::string>& numeric, Notes& notes);

struct World {
  std::string file;
  std::vector<Rect> corridors;
  double x = 0, z = 0, yaw_deg = 0;
};

struct ReplayLog {
  Columns c;
  std::string frames_dir;  // empty when no frames are known
  bool has_truth = false;
  Columns truth;
  double hfov_deg = 56;
};

struct SimLog {
  Columns c;
  bool has_world = false;
  World world;
};

struct FlightLog {
  std::string file;
  std::string origin;  // "binary recorder file ..." or "CSV"
  Columns ticks, tasks, events;
};

struct Summary {
  std::string file;
  Json json;
};

struct Inputs {
  std::vector<ReplayLog> replays;
  std::vector<SimLog> sims;
  std::vector<FlightLog> flights;
  std::vector<Summary> summaries;
  std::vector<Columns> truths;  // truth tables given as LOG arguments
  std::vector<World> worlds;    // world files given as LOG arguments
  std::vector<std::string> read_ok;  // one line per file read, for the page
};

// Reads a whole file; false with a note on failure.
bool read_file(const std::string& path, std::string& out, Notes& notes);

// Loads one LOG argument of any kind into `in`. False when nothing could be read from it.
bool load_log(const std::string& path, Inputs& in, Notes& notes);

bool load_world(const std::string& path, World& out, Notes& notes);
bool load_truth(const std::string& path, Columns& out, Notes& notes);

// True when `path` names an existing regular file / directory.
bool is_file(const std::string& path);
bool is_dir(const std::string& path);
std::string dir_name(const std::string& path);  // "." when there is no slash

}  // namespace lrnav::report
