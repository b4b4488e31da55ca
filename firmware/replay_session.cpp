// SPDX-License-Identifier: MIT
#include "firmware/replay_session.h"

#include <chrono>
#include <cmath>

#include "drivers/file/frame_dir.h"
#include "drivers/file/image_file.h"

namespace lrnav::fw {

namespace {

std::string base_name(const std::string& path) {
  const size_t s = path.rfind('/');
  return s == std::string::npos ? path : path.substr(s + 1);
}

void cell(std::FILE* f, bool valid, double v, const char* fmt = "%.3f") {
  std::fputc(',', f);
  if (valid && std::isfinite(v)) std::fprintf(f, fmt, v);
}

// File names go into a CSV cell: quote them when they contain a comma, quote or newline.
void name_cell(std::FILE* f, const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) { std::fputs(s.c_str(), f); return; }
  std::fputc('"', f);
  for (char c : s) {
    if (c == '"') std::fputc('"', f);
    std::fputc(c == '\n' || c == '\r' ? ' ' : c, f);
  }
  std::fputc('"', f);
}

}  // namespace

bool load_calibration(const std::string& path, Calibration& cal, std::string& error) {
  std::string text;
  if (!drv::read_text_file(path, text, error).ok()) return false;
  CalibrationError ce;
  if (!parse_calibration(text.data(), text.size(), cal, ce).ok()) {
    error = path + ":" + std::to_string(ce.line) + ": " + ce.what;
    return false;
  }
  return true;
}

Status load_dir(const std::string& dir, DecimateMode mode, bool quiet, LoadedDir& out, std::string& error) {
  out = LoadedDir{};
  std::vector<std::string> files;
  if (Status s = drv::list_frame_files(dir, files, error); !s.ok()) return s;
  if (files.empty()) {
    error = dir + ": no image files (*.pgm, *.jpg, *.jpeg)";
    return Errc::not_supported;
  }
  drv::GreyImage img;
  out.frames.resize(files.size());
  out.ok.resize(files.size(), false);
  for (size_t k = 0; k < files.size(); ++k) {
    out.files.push_back(base_name(files[k]));
    std::string err;
    Status s = drv::read_image(files[k], NavFrame::kWidth, NavFrame::kHeight, img, err);
    if (s.ok()) {
      s = decimate(img.view(), mode, out.frames[k]);
      if (!s.ok()) err = files[k] + ": cannot decimate to the frame size";
    }
    if (!s.ok()) {
      if (!quiet) std::fprintf(stderr, "lrnav: %s\n", err.c_str());
      continue;
    }
    out.ok[k] = true;
  }
  return {};
}

Status replay_frames(const LoadedDir& d, const ReplayOptions& opt, std::vector<FrameRecord>& records,
                     std::string& error) {
  records.clear();
  static NavPerception perception;  // large; one at a time
  if (Status s = perception.init(opt.perception, opt.calibration); !s.ok()) {
    error = "perception: invalid configuration or calibration";
    return s;
  }
  records.resize(d.frames.size());
  for (size_t k = 0; k < d.frames.size(); ++k) {
    FrameRecord& r = records[k];
    r.file = d.files[k];
    if (!d.ok[k]) continue;
    r.read_ok = true;
    const int64_t t_us = static_cast<int64_t>(std::llround(static_cast<double>(k) * 1e6 / opt.fps));
    const auto t0 = std::chrono::steady_clock::now();
    r.out = perception.process(d.frames[k], t_us, static_cast<float>(opt.speed_mps));
    const auto t1 = std::chrono::steady_clock::now();
    r.proc_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  }
  return {};
}

Status replay_dir(const std::string& dir, const ReplayOptions& opt, std::vector<FrameRecord>& records,
                  std::string& error) {
  LoadedDir d;
  if (Status s = load_dir(dir, opt.mode, opt.quiet, d, error); !s.ok()) return s;
  return replay_frames(d, opt, records, error);
}

void write_replay_header(std::FILE* f) {
  std::fputs("frame,file,valid,gated,heading_deg,heading_raw_deg,col_entropy,col_symmetry,col_phase,col_vp,"
             "col_lights,distance_m,dist_ttc_m,dist_jeffrey_m,dist_entropy_m,proc_us,entropy,heading_sd_deg\n",
             f);
}

void write_replay_row(std::FILE* f, size_t frame, const FrameRecord& r) {
  const PerceptionOutput& o = r.out;
  const bool ok = r.read_ok && o.valid;
  std::fprintf(f, "%zu,", frame);
  name_cell(f, r.file);
  std::fprintf(f, ",%d,%d", ok ? 1 : 0, ok && o.gated ? 1 : 0);
  cell(f, ok && o.heading_valid, o.heading_deg);
  cell(f, ok && o.heading_raw_valid, o.heading_raw_deg);
  for (int i = 0; i < kHeadingMeasures; ++i) cell(f, ok && o.col[i].valid, o.col[i].col);
  cell(f, ok && o.distance_valid, o.distance_m);
  for (int i = 0; i < kDistanceMeasures; ++i) cell(f, ok && o.dist_valid[i], o.dist_m[i]);
  cell(f, r.read_ok, r.proc_us, "%.1f");
  cell(f, r.read_ok, o.entropy, "%.4f");
  cell(f, ok && o.heading_valid, o.heading_sigma_deg);
  std::fputc('\n', f);
}

}  // namespace lrnav::fw
