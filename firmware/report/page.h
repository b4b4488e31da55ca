// SPDX-License-Identifier: MIT
// The report page: one self-contained HTML file (inline CSS and SVG, frames as data: URIs,
// a Content-Security-Policy that forbids every fetch) with a section per log read, a CPU
// section and, at the top, every note of what could not be read.
#pragma once

#include <string>
#include <vector>

#include "firmware/report/logs.h"
#include "firmware/report/notes.h"

namespace lrnav::report {

struct Options {
  double hfov_deg = 56;
  bool hfov_given = false;
  std::vector<long> moments;  // frame numbers for the strip; empty = chosen automatically
  int strip = 6;              // number of frames in an automatic strip
  std::string title = "lrnav report";
};

std::string render_page(const Inputs& in, const Options& opt, Notes& notes);

// Pieces shared by the sections (page_*.cpp).
std::string html_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                       size_t max_rows = 400);
std::string esc(const std::string& s);
std::string section_replay(const ReplayLog& r, size_t index, const Options& opt, Notes& notes);
std::string section_sim(const SimLog& s, size_t index, Notes& notes);
std::string section_flight(const FlightLog& f, size_t index, Notes& notes);
std::string section_cpu(const Inputs& in, Notes& notes);

// State segments and transitions from a per-row state label and time.
struct Transition {
  size_t row = 0;
  double t = 0;
  std::string from, to, reason;
};
void state_runs(const std::vector<double>& t, const std::vector<std::string>& state, std::vector<struct Segment>& segs,
                std::vector<Transition>& trans);

}  // namespace lrnav::report
