// SPDX-License-Identifier: MIT
#include "firmware/report/page.h"

#include <algorithm>
#include <cmath>

#include "firmware/report/svg.h"

namespace lrnav::report {

std::string esc(const std::string& s) { return xml_escape(s); }

std::string html_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                       size_t max_rows) {
  std::string s = "<table><thead><tr>";
  for (const std::string& h : header) s += "<th>" + esc(h) + "</th>";
  s += "</tr></thead><tbody>";
  for (size_t i = 0; i < rows.size() && i < max_rows; ++i) {
    s += "<tr>";
    for (const std::string& c : rows[i]) s += "<td>" + esc(c) + "</td>";
    s += "</tr>";
  }
  s += "</tbody></table>";
  if (rows.size() > max_rows)
    s += "<p class=\"small\">" + std::to_string(rows.size() - max_rows) + " more rows not shown.</p>";
  return s;
}

void state_runs(const std::vector<double>& t, const std::vector<std::string>& state, std::vector<Segment>& segs,
                std::vector<Transition>& trans) {
  const size_t n = std::min(t.size(), state.size());
  size_t start = n;
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t[i])) continue;
    if (start == n) {
      start = i;
      continue;
    }
    if (state[i] != state[start]) {
      segs.push_back({t[start], t[i], state[start]});
      trans.push_back({i, t[i], state[start], state[i], ""});
      start = i;
    }
  }
  if (start < n) {
    size_t last = n - 1;
    while (last > start && !std::isfinite(t[last])) --last;
    segs.push_back({t[start], t[last], state[start]});
  }
}

namespace {

const char* kStyle = R"(
body{font-family:sans-serif;margin:16px 24px;color:#222;max-width:1000px}
h1{font-size:22px;margin:4px 0}h2{font-size:18px;border-bottom:2px solid #ccc;padding-bottom:2px;margin-top:28px}
h3{font-size:15px;margin:16px 0 4px}
.notes{border:2px solid #d62728;background:#fff3f3;padding:6px 12px;margin:10px 0}
.notes li{font-family:monospace;font-size:12px}
.ok{font-size:12px;color:#555}
table{border-collapse:collapse;font-size:12px;margin:6px 0}
td,th{border:1px solid #ccc;padding:2px 6px;text-align:left}th{background:#f0f0f0}
svg.plot{display:block;margin:6px 0;background:#fafafa;border:1px solid #ddd}
.strip{display:flex;flex-wrap:wrap;gap:10px}
.tile{font-size:11px;width:256px}
.tile svg{display:block;border:1px solid #444;background:#000}
.small{font-size:12px;color:#555}
.key span{display:inline-block;margin-right:12px;font-size:12px}
.key i{display:inline-block;width:14px;height:4px;margin-right:4px;vertical-align:middle}
)";

}  // namespace

std::string render_page(const Inputs& in, const Options& opt, Notes& notes) {
  std::string body;
  size_t k = 0;
  for (const ReplayLog& r : in.replays) body += section_replay(r, k++, opt, notes);
  k = 0;
  for (const SimLog& s : in.sims) body += section_sim(s, k++, notes);
  k = 0;
  for (const FlightLog& f : in.flights) body += section_flight(f, k++, notes);
  body += section_cpu(in, notes);
  if (in.replays.empty() && in.sims.empty() && in.flights.empty() && !in.truths.empty()) {
    body += "<h2>Truth</h2><p>Only truth tables were given; pass the replay log beside them to compare.</p>";
  }

  std::string s = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  s += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data:; style-src "
       "'unsafe-inline'\">\n";
  s += "<meta name=\"viewport\" content=\"width=device-width\">\n<title>" + esc(opt.title) + "</title>\n<style>" +
       kStyle + "</style></head><body>\n";
  s += "<h1>" + esc(opt.title) + "</h1>\n<p class=\"ok\">Read:<br>";
  for (const std::string& r : in.read_ok) s += esc(r) + "<br>";
  s += "</p>\n<p class=\"ok\">Sections: ";
  std::string nav;
  auto link = [&](const std::string& id, const std::string& text) {
    nav += (nav.empty() ? "" : " · ") + std::string("<a href=\"#") + id + "\">" + esc(text) + "</a>";
  };
  for (size_t i = 0; i < in.replays.size(); ++i) link("replay" + std::to_string(i), "replay " + in.replays[i].c.file);
  for (size_t i = 0; i < in.sims.size(); ++i) link("sim" + std::to_string(i), "sim " + in.sims[i].c.file);
  for (size_t i = 0; i < in.flights.size(); ++i) link("flight" + std::to_string(i), "flight recorder " + in.flights[i].file);
  if (body.find("<section id=\"cpu\">") != std::string::npos) link("cpu", "CPU per task");
  s += nav + "</p>\n";
  if (!notes.empty()) {
    s += "<div class=\"notes\" id=\"notes\"><b>Could not read everything (" + std::to_string(notes.all().size()) +
         " notes):</b><ul>";
    // Grouped by file (in the order the files were read), then by line.
    std::vector<Note> sorted = notes.all();
    std::vector<std::string> files;
    for (const Note& n : sorted)
      if (std::find(files.begin(), files.end(), n.file) == files.end()) files.push_back(n.file);
    std::stable_sort(sorted.begin(), sorted.end(), [&](const Note& a, const Note& b) {
      const auto fa = std::find(files.begin(), files.end(), a.file), fb = std::find(files.begin(), files.end(), b.file);
      return fa != fb ? fa < fb : a.line < b.line;
    });
    size_t shown = 0;
    for (const Note& n : sorted) {
      if (++shown > 200) break;
      s += "<li>" + esc(n.file) + (n.line > 0 ? ":" + std::to_string(n.line) : std::string()) + ": " + esc(n.what) +
           "</li>";
    }
    if (notes.all().size() > 200) s += "<li>… " + std::to_string(notes.all().size() - 200) + " more</li>";
    s += "</ul></div>\n";
  }
  s += body;
  s += "\n<p class=\"small\">Generated by lrnav report. Self-contained: no script, no fetch.</p></body></html>\n";
  return s;
}

}  // namespace lrnav::report
