// SPDX-License-Identifier: MIT
// lrnav record --device /dev/videoN --frames N --out DIR [--full] [--fps HZ]
// Writes frame_000000.pgm ... (NavFrame size, or the whole grey image with --full) and
// frames.csv (frame,t_s,file): a folder that lrnav replay reads as it is.
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "drivers/v4l2/fourcc.h"
#include "drivers/v4l2/kernel_v4l2_device.h"
#include "drivers/v4l2/monotonic_clock.h"
#include "firmware/camera_options.h"
#include "firmware/commands.h"

namespace lrnav::fw {

namespace {

bool make_dirs(const std::string& path) {
  std::string cur;
  size_t i = 0;
  while (i <= path.size()) {
    const size_t slash = path.find('/', i);
    const size_t end = slash == std::string::npos ? path.size() : slash;
    cur = path.substr(0, end);
    if (!cur.empty() && ::mkdir(cur.c_str(), 0755) != 0 && errno != EEXIST) return false;
    if (slash == std::string::npos) break;
    i = slash + 1;
  }
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool write_pgm(const std::string& path, const GreyView& v) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  bool ok = std::fprintf(f, "P5\n%d %d\n255\n", v.width, v.height) > 0;
  for (int y = 0; ok && y < v.height; ++y) {
    const uint8_t* row = v.data + static_cast<ptrdiff_t>(y) * v.stride;
    if (v.pixel_step == 1) {
      ok = std::fwrite(row, 1, static_cast<size_t>(v.width), f) == static_cast<size_t>(v.width);
    } else {
      for (int x = 0; ok && x < v.width; ++x) ok = std::fputc(row[x * v.pixel_step], f) != EOF;
    }
  }
  return std::fclose(f) == 0 && ok;
}

}  // namespace

int cmd_record(int argc, char** argv) {
  Args a("record", "--device /dev/videoN --frames N --out DIR [--full] [--fps HZ]");
  declare_camera_options(a, "30");
  a.option("--frames", "N", "number of frames to record");
  a.option("--out", "DIR", "output folder (created if missing)");
  a.flag("--full", "write the whole grey image instead of the 32x24 frame");
  a.option("--timeout-ms", "MS", "stall timeout per frame", "200");
  a.option("--give-up-s", "S", "fail when no frame arrives for this long", "10");
  if (!a.parse(argc, argv)) return a.help_requested() ? 0 : 2;
  if (!a.positional().empty()) {
    std::fprintf(stderr, "lrnav record: unexpected argument '%s'\n", a.positional()[0].c_str());
    return 2;
  }
  auto cfg = std::make_unique<v4l2::V4l2Config>();
  if (!read_camera_options(a, "record", *cfg)) return 2;
  long frames = 0, timeout_ms = 0;
  double give_up_s = 0;
  if (!a.get_int("--frames", 1, 100000000, frames)) return 2;
  if (!a.get_int("--timeout-ms", 10, 60000, timeout_ms)) return 2;
  if (!a.get_double("--give-up-s", 0.1, 3600, give_up_s)) return 2;
  const char* out_c = a.value("--out");
  if (out_c == nullptr || *out_c == '\0') {
    std::fprintf(stderr, "lrnav record: option '--out' is required\n");
    return 2;
  }
  const std::string out = out_c;
  if (!make_dirs(out)) {
    std::fprintf(stderr, "lrnav record: option '--out': cannot create folder '%s': %s\n", out_c, std::strerror(errno));
    return 2;
  }
  cfg->keep_full = a.has("--full");
  cfg->stall_timeout_ms = static_cast<int32_t>(timeout_ms);

  StderrLog log;
  log.threshold = hal::LogLevel::debug;  // every driver message, as before
  v4l2::KernelV4l2Device dev;
  v4l2::MonotonicClock clock;
  auto cam = std::make_unique<v4l2::V4l2Camera>(dev, clock, log, *cfg);
  return record_frames(*cam, clock, out, frames, static_cast<int32_t>(timeout_ms), give_up_s);
}

int record_frames(v4l2::V4l2Camera& cam, hal::Clock& clock, const std::string& out, long frames,
                  int32_t timeout_ms, double give_up_s) {
  const char* out_c = out.c_str();
  const bool full = cam.config().keep_full;
  const v4l2::V4l2Config& cfg = cam.config();
  if (Status s = cam.start(); !s.ok()) return 1;  // the driver logged why, naming the device
  const v4l2::StreamInfo& si = cam.stream();
  std::fprintf(stderr, "lrnav record: %s %ux%u from %s into %s\n", v4l2::fourcc_name(si.fourcc).s, si.width,
               si.height, cfg.device, out_c);

  FILE* csv = std::fopen((out + "/frames.csv").c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "lrnav record: cannot write '%s/frames.csv': %s\n", out_c, std::strerror(errno));
    return 2;
  }
  std::fprintf(csv, "frame,t_s,file\n");
  auto frame = std::make_unique<hal::CapturedFrame>();
  int64_t t0 = 0, last_ok = clock.now_us();
  long n = 0;
  int rc = 0;
  while (n < frames) {
    Status s = cam.next_frame(*frame, timeout_ms);
    if (!s.ok()) {
      if (cam.status().state == hal::CameraState::failed) {
        std::fprintf(stderr, "lrnav record: camera failed: %s\n", cam.last_error());
        rc = 1;
        break;
      }
      if (clock.now_us() - last_ok > static_cast<int64_t>(give_up_s * 1e6)) {
        std::fprintf(stderr, "lrnav record: no frame for %.1f s (%s), giving up after %ld frames\n", give_up_s,
                     errc_name(s.code), n);
        rc = 1;
        break;
      }
      continue;  // stall or loss: the driver recovers by itself
    }
    last_ok = clock.now_us();
    if (n == 0) t0 = frame->t_us;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06ld.pgm", n);
    const GreyView v = full ? cam.full_image()
                            : GreyView{frame->frame.px.data(), NavFrame::kWidth, NavFrame::kHeight, NavFrame::kWidth, 1};
    if (!v.valid() || !write_pgm(out + "/" + name, v)) {
      std::fprintf(stderr, "lrnav record: cannot write '%s/%s': %s\n", out_c, name, std::strerror(errno));
      rc = 1;
      break;
    }
    std::fprintf(csv, "%ld,%.6f,%s\n", n, static_cast<double>(frame->t_us - t0) / 1e6, name);
    ++n;
  }
  if (std::fclose(csv) != 0) rc = rc ? rc : 1;
  const hal::CameraStatus st = cam.status();
  cam.stop();
  std::fprintf(stderr, "lrnav record: %ld frames written (%u stalls, %u corrupt, %u restarts)\n", n, st.stalls,
               st.corrupt, st.restarts);
  return rc;
}

}  // namespace lrnav::fw
