// SPDX-License-Identifier: MIT
// lrnav report LOG... -o report.html: one self-contained HTML page of what the robot saw
// and decided, from replay, sim and flight-recorder logs (see docs/report.md). What could
// not be read is listed on the page and on stderr; the exit status is 2 only when nothing
// at all could be read (or the page could not be written).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "firmware/args.h"
#include "firmware/commands.h"
#include "firmware/report/json.h"
#include "firmware/report/logs.h"
#include "firmware/report/page.h"

namespace lrnav::fw {
namespace {

using report::Notes;

// The frames folder of a replay log: --frames, else the folder of the `file` column's paths,
// else the log's own folder when the file column's names are there.
std::string frames_dir_of(const report::ReplayLog& r, const char* given) {
  if (given) return given;
  for (size_t i = 0; i < r.c.n; ++i) {
    const std::string f = r.c.str("file", i);
    if (f.empty()) continue;
    if (f.find('/') == std::string::npos) {
      // Plain names: the frames may sit beside the log.
      const std::string beside = report::dir_name(r.c.file);
      if (report::is_file(beside + "/" + f)) return beside;
      break;
    }
    const std::string d = report::dir_name(f);
    if (report::is_dir(d)) return d;
    if (f[0] != '/') {
      const std::string rel = report::dir_name(r.c.file) + "/" + d;
      if (report::is_dir(rel)) return rel;
    }
    break;
  }
  return "";
}

// meta.json's hfov_deg beside the frames, when present.
bool meta_hfov(const std::string& dir, double& out) {
  const std::string path = dir + "/meta.json";
  if (!report::is_file(path)) return false;
  Notes ignore;
  std::string text, err;
  report::Json j;
  if (!report::read_file(path, text, ignore) || !report::parse_json(text, j, err)) return false;
  const report::Json* h = j.find("hfov_deg");
  if (!h || !h->is_number() || h->num <= 1 || h->num >= 179) return false;
  out = h->num;
  return true;
}

bool parse_moments(const char* s, std::vector<long>& out) {
  std::string cur;
  for (const char* p = s;; ++p) {
    if (*p == ',' || *p == '\0') {
      long v;
      if (!parse_long(cur.c_str(), v) || v < 0) return false;
      out.push_back(v);
      cur.clear();
      if (*p == '\0') break;
    } else {
      cur.push_back(*p);
    }
  }
  return !out.empty();
}

}  // namespace

int cmd_report(int argc, char** argv) {
  // "-o FILE" is the documented spelling; Args knows long options only.
  std::vector<std::string> store(argv, argv + argc);
  for (std::string& a : store)
    if (a == "-o") a = "--output";
  std::vector<char*> av;
  for (std::string& a : store) av.push_back(a.data());
  const int ac = static_cast<int>(av.size());

  Args a("report", "LOG... -o report.html [options]");
  a.option("--output", "FILE", "the HTML page to write (also -o FILE)");
  a.option("--frames", "DIR", "frames of the replay log (default: the folder of its file column)");
  a.option("--truth", "FILE", "truth.csv of the replay log (default: DIR/truth.csv)");
  a.option("--world", "FILE", "world TOML of the sim log, to draw its corridors");
  a.option("--summary", "FILE", "sim --json summary (per-task CPU)");
  a.option("--hfov", "DEG", "horizontal field of view for the measures' columns (default: DIR/meta.json, else 56)");
  a.option("--moments", "F,F,...", "frame numbers to show in the frame strip (default: chosen)");
  a.option("--strip", "N", "number of frames in a chosen strip", "6");
  a.option("--title", "TEXT", "page title", "lrnav report");
  if (!a.parse(ac, av.data())) return a.help_requested() ? 0 : 2;
  if (!a.has("--output")) {
    std::fprintf(stderr, "lrnav report: -o FILE is required (where to write the page)\n");
    return 2;
  }
  if (a.positional().empty() && !a.has("--summary")) {
    std::fprintf(stderr, "lrnav report: expected at least one LOG (replay, sim or flight-recorder log)\n");
    return 2;
  }
  report::Options opt;
  opt.title = a.value("--title");
  long strip = 6;
  if (!a.get_int("--strip", 1, 64, strip)) return 2;
  opt.strip = static_cast<int>(strip);
  if (a.has("--hfov")) {
    if (!a.get_double("--hfov", 1, 179, opt.hfov_deg)) return 2;
    opt.hfov_given = true;
  }
  if (a.has("--moments") && !parse_moments(a.value("--moments"), opt.moments)) {
    std::fprintf(stderr, "lrnav report: --moments: '%s' is not a list of frame numbers like 0,20,40\n",
                 a.value("--moments"));
    return 2;
  }

  Notes notes;
  report::Inputs in;
  bool any = false;
  for (const std::string& p : a.positional()) any = report::load_log(p, in, notes) || any;
  if (a.has("--summary")) any = report::load_log(a.value("--summary"), in, notes) || any;

  // Worlds for the sim logs.
  if (a.has("--world")) {
    report::World w;
    if (report::load_world(a.value("--world"), w, notes)) {
      in.worlds.insert(in.worlds.begin(), w);
      in.read_ok.push_back(std::string(a.value("--world")) + ": world, " + std::to_string(w.corridors.size()) + " corridors");
    }
  }
  for (report::SimLog& s : in.sims)
    if (!in.worlds.empty()) {
      s.world = in.worlds.front();
      s.has_world = true;
    }
  if (!in.worlds.empty() && in.sims.empty()) notes.add(in.worlds.front().file, 0, "a world was given but no sim log to draw on it");

  // Frames and truth for the replay logs.
  const char* frames = a.value("--frames");
  if (frames && !report::is_dir(frames)) {
    notes.add(frames, 0, "--frames: not a directory; no frame strip");
    frames = nullptr;
  }
  report::Columns truth_arg;
  bool have_truth_arg = false;
  if (a.has("--truth")) {
    have_truth_arg = report::load_truth(a.value("--truth"), truth_arg, notes);
    if (have_truth_arg) in.read_ok.push_back(std::string(a.value("--truth")) + ": truth, " + std::to_string(truth_arg.n) + " rows");
  } else if (!in.truths.empty()) {
    truth_arg = in.truths.front();
    have_truth_arg = true;
  }
  for (report::ReplayLog& r : in.replays) {
    r.frames_dir = frames_dir_of(r, frames);
    if (have_truth_arg) {
      r.truth = truth_arg;
      r.has_truth = true;
    } else if (!r.frames_dir.empty() && report::is_file(r.frames_dir + "/truth.csv")) {
      r.has_truth = report::load_truth(r.frames_dir + "/truth.csv", r.truth, notes);
      if (r.has_truth) in.read_ok.push_back(r.frames_dir + "/truth.csv: truth, " + std::to_string(r.truth.n) + " rows");
    }
    r.hfov_deg = opt.hfov_deg;
    if (!opt.hfov_given && !r.frames_dir.empty()) meta_hfov(r.frames_dir, r.hfov_deg);
  }

  if (!any) {
    for (const report::Note& n : notes.all())
      std::fprintf(stderr, "lrnav report: %s%s%s: %s\n", n.file.c_str(), n.line > 0 ? ":" : "",
                   n.line > 0 ? std::to_string(n.line).c_str() : "", n.what.c_str());
    std::fprintf(stderr, "lrnav report: nothing could be read; no page written\n");
    return 2;
  }
  const std::string page = report::render_page(in, opt, notes);
  const char* out = a.value("--output");
  std::FILE* f = std::fopen(out, "wb");
  if (!f) {
    std::fprintf(stderr, "lrnav report: cannot write %s: %s\n", out, std::strerror(errno));
    return 2;
  }
  const bool ok = std::fwrite(page.data(), 1, page.size(), f) == page.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) {
    std::fprintf(stderr, "lrnav report: writing %s failed: %s\n", out, std::strerror(errno));
    return 2;
  }
  for (const report::Note& n : notes.all())
    std::fprintf(stderr, "lrnav report: note: %s%s%s: %s\n", n.file.c_str(), n.line > 0 ? ":" : "",
                 n.line > 0 ? std::to_string(n.line).c_str() : "", n.what.c_str());
  std::fprintf(stderr, "lrnav report: wrote %s (%zu bytes, %zu notes)\n", out, page.size(), notes.all().size());
  return 0;
}

}  // namespace lrnav::fw
