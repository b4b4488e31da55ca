// SPDX-License-Identifier: MIT
// Runs inside the test VM against the kernel's vivid driver (tests/vm/v4l2-test.sh):
//   lrnav_v4l2_vm_check formats  --device D               usable formats vivid offers, one a line
//   lrnav_v4l2_vm_check capture  --device D --format F [--frames N] [--size WxH] [--fps HZ]
//       captures N frames, checks size, frame rate and the 75% colour-bar pattern, then stops,
//       restarts the stream and checks again
//   lrnav_v4l2_vm_check stall    --device D --format F   vivid stops delivering: timeout, restart
//   lrnav_v4l2_vm_check unplug   --device D --format F --unplug CMD [--unload CMD] --replug CMD
//       streams, runs CMD (which removes vivid mid-stream), checks the driver reports the loss
//       and releases the device, runs the unload CMD (rmmod), then the replug CMD and checks the stream comes back.
// Every check prints "CHECK <what>: ok|FAIL ..."; the exit status is the number of failures.
#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "drivers/v4l2/fourcc.h"
#include "drivers/v4l2/kernel_v4l2_device.h"
#include "drivers/v4l2/monotonic_clock.h"
#include "drivers/v4l2/v4l2_camera.h"

namespace {

using namespace lrnav;
using namespace lrnav::v4l2;

int g_failures = 0;

void check(bool ok, const char* what, const char* fmt = "", ...) __attribute__((format(printf, 3, 4)));
void check(bool ok, const char* what, const char* fmt, ...) {
  char detail[512];
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(detail, sizeof detail, fmt, ap);
  va_end(ap);
  std::printf("CHECK %s: %s%s%s\n", what, ok ? "ok" : "FAIL", detail[0] ? " - " : "", detail);
  std::fflush(stdout);
  if (!ok) ++g_failures;
}

class StdoutLog final : public hal::Log {
 public:
  void write(hal::LogLevel level, const char* component, const char* message) override {
    std::printf("  [%s %d] %s\n", component, static_cast<int>(level), message);
    std::fflush(stdout);
  }
};

struct Options {
  std::string device = "/dev/video0";
  std::string format = "YUYV";
  std::string unplug, unload, replug;
  int frames = 30;
  uint32_t width = 640, height = 480;
  double fps = 30;
};

// vivid draws text over the picture by default; switch it off and select the 75% colour bars,
// through its own controls (found by name, as their ids are private to the driver).
void prepare_vivid(const std::string& device) {
  const int fd = ::open(device.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return;
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  for (int guard = 0; guard < 512 && ::ioctl(fd, VIDIOC_QUERYCTRL, &q) == 0; ++guard) {
    const char* name = reinterpret_cast<const char*>(q.name);
    int value = -1;
    if (std::strcmp(name, "OSD Text Mode") == 0) value = 2;       // None
    if (std::strcmp(name, "Test Pattern") == 0) value = 0;        // 75% Colorbar
    if (std::strcmp(name, "Horizontal Movement") == 0) value = 3; // No Movement
    if (value >= 0) {
      v4l2_control c{q.id, value};
      if (::ioctl(fd, VIDIOC_S_CTRL, &c) != 0) std::printf("  note: cannot set '%s'\n", name);
    }
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  ::close(fd);
}

// Sets one of vivid's controls by name on a second descriptor (controls can change mid-stream).
bool set_vivid_control(const std::string& device, const char* wanted, int value) {
  const int fd = ::open(device.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return false;
  bool done = false;
  v4l2_queryctrl q{};
  q.id = V4L2_CTRL_FLAG_NEXT_CTRL;
  for (int guard = 0; guard < 512 && !done && ::ioctl(fd, VIDIOC_QUERYCTRL, &q) == 0; ++guard) {
    if (std::strcmp(reinterpret_cast<const char*>(q.name), wanted) == 0) {
      v4l2_control c{q.id, value};
      done = ::ioctl(fd, VIDIOC_S_CTRL, &c) == 0;
    }
    q.id |= V4L2_CTRL_FLAG_NEXT_CTRL;
  }
  ::close(fd);
  return done;
}

// vivid's default picture: eight vertical 75% colour bars, white, yellow, cyan, green, magenta,
// red, blue, black (R, G, B each 0 or 0.75). Their luma depends on the format: the kernel's
// test-pattern generator (v4l2-tpg) encodes YUYV as BT.601 limited range (16..235) and GREY
// with Rec. 709 weights at full range (0..255).
struct BarRgb {
  int r, g, b;
};
constexpr BarRgb kBars[8] = {{1, 1, 1}, {1, 1, 0}, {0, 1, 1}, {0, 1, 0}, {1, 0, 1}, {1, 0, 0}, {0, 0, 1}, {0, 0, 0}};

void nominal_bars(uint32_t fourcc, int out[8]) {
  const bool grey = fourcc == kFourccGrey;
  const double kr = grey ? 0.2126 : 0.299, kb = grey ? 0.0722 : 0.114, kg = 1.0 - kr - kb;
  const double lo = grey ? 0.0 : 16.0, span = grey ? 255.0 : 219.0;
  for (int i = 0; i < 8; ++i)
    out[i] = static_cast<int>(std::lround(lo + span * 0.75 * (kr * kBars[i].r + kg * kBars[i].g + kb * kBars[i].b)));
}

bool pattern_matches(const NavFrame& f, uint32_t fourcc, char* why, size_t n) {
  int nominal[8];
  nominal_bars(fourcc, nominal);
  static_assert(NavFrame::kWidth % 8 == 0, "eight bars over the frame width");
  const int per_bar = NavFrame::kWidth / 8;
  int worst_flat = 0, worst_nominal = 0;
  double prev = 1e9;
  bool decreasing = true;
  char means[128] = {};
  size_t len = 0;
  for (int b = 0; b < 8; ++b) {
    int lo = 255, hi = 0;
    long sum = 0;
    for (int y = 0; y < NavFrame::kHeight; ++y)
      for (int x = b * per_bar; x < (b + 1) * per_bar; ++x) {
        const int v = f.at(x, y);
        lo = v < lo ? v : lo;
        hi = v > hi ? v : hi;
        sum += v;
      }
    const double mean = static_cast<double>(sum) / (per_bar * NavFrame::kHeight);
    worst_flat = hi - lo > worst_flat ? hi - lo : worst_flat;
    const int dev = static_cast<int>(std::lround(std::fabs(mean - nominal[b])));
    worst_nominal = dev > worst_nominal ? dev : worst_nominal;
    if (mean >= prev) decreasing = false;
    prev = mean;
    len += static_cast<size_t>(std::snprintf(means + len, sizeof means - len, "%s%.0f", b ? "," : "", mean));
  }
  std::snprintf(why, n, "bar luma %s (nominal %d,%d,%d,%d,%d,%d,%d,%d), spread within a bar %d, worst error %d", means,
                nominal[0], nominal[1], nominal[2], nominal[3], nominal[4], nominal[5], nominal[6], nominal[7],
                worst_flat, worst_nominal);
  return decreasing && worst_flat <= 3 && worst_nominal <= 4;
}

std::unique_ptr<V4l2Config> make_config(const Options& o) {
  auto cfg = std::make_unique<V4l2Config>();
  cfg->set_device(o.device.c_str());
  uint32_t code = 0;
  if (!parse_fourcc(o.format.c_str(), code)) {
    std::printf("unknown format '%s'\n", o.format.c_str());
    std::exit(2);
  }
  cfg->request.formats = {code, 0, 0, 0};
  cfg->request.n_formats = 1;
  cfg->request.width = o.width;
  cfg->request.height = o.height;
  cfg->request.fps = o.fps;
  cfg->stall_timeout_ms = 1000;  // TCG is slow: a generous stall timeout inside the VM
  return cfg;
}

// Captures n frames; checks size, rate (buffer timestamps against the negotiated interval,
// and the delivered rate) and the pattern of every frame.
void capture_run(V4l2Camera& cam, const Options& o, int n, const char* label) {
  const StreamInfo& si = cam.stream();
  char what[96];
  std::snprintf(what, sizeof what, "%s %s format", label, o.format.c_str());
  check(si.fourcc == cam.config().request.formats[0], what, "negotiated %s %ux%u bytesperline %u, %u buffers",
        fourcc_name(si.fourcc).s, si.width, si.height, si.bytesperline, si.n_buffers);
  std::snprintf(what, sizeof what, "%s %s size", label, o.format.c_str());
  check(si.width == o.width && si.height == o.height, what, "%ux%u (asked %ux%u)", si.width, si.height, o.width,
        o.height);
  MonotonicClock clock;
  auto f = std::make_unique<hal::CapturedFrame>();
  int got = 0, bad_pattern = 0, errors = 0;
  int64_t t_first = 0, t_last = 0, wall0 = 0;
  uint32_t seq_first = 0, seq_last = 0;
  char why[256] = {}, first_bad[256] = {};
  for (int i = 0; i < n * 3 && got < n; ++i) {
    const Status s = cam.next_frame(*f, -1);
    if (!s.ok()) {
      ++errors;
      continue;
    }
    if (got == 0) {
      t_first = f->t_us;
      seq_first = f->sequence;
      wall0 = clock.now_us();
      std::snprintf(why, sizeof why, "first frame");
    }
    t_last = f->t_us;
    seq_last = f->sequence;
    if (!pattern_matches(f->frame, cam.stream().fourcc, why, sizeof why)) {
      if (bad_pattern++ == 0) std::snprintf(first_bad, sizeof first_bad, "%s", why);
    }
    ++got;
  }
  const double wall_s = static_cast<double>(clock.now_us() - wall0) / 1e6;
  std::snprintf(what, sizeof what, "%s %s frames", label, o.format.c_str());
  check(got == n, what, "%d of %d delivered, %d errors on the way", got, n, errors);
  if (got < 2) return;
  const double nominal = si.interval.num ? 1e6 * si.interval.num / si.interval.den : 0;
  const double per_seq = static_cast<double>(t_last - t_first) / (seq_last - seq_first ? seq_last - seq_first : 1);
  std::snprintf(what, sizeof what, "%s %s rate", label, o.format.c_str());
  const double delivered = (got - 1) / (wall_s > 0 ? wall_s : 1e-9);
  check(nominal > 0 && std::fabs(per_seq - nominal) <= 0.05 * nominal && delivered >= 0.25 * 1e6 / nominal, what,
        "negotiated %u/%u s (%.2f fps); timestamps %.0f us per sequence step; delivered %.2f fps, %u sequence gaps",
        si.interval.num, si.interval.den, nominal > 0 ? 1e6 / nominal : 0.0, per_seq, delivered,
        (seq_last - seq_first) - static_cast<uint32_t>(got - 1));
  std::snprintf(what, sizeof what, "%s %s pattern", label, o.format.c_str());
  check(bad_pattern == 0, what, "%d of %d frames match; %s", got - bad_pattern, got, bad_pattern ? first_bad : why);
}

int cmd_formats(const Options& o) {
  StdoutLog log;
  KernelV4l2Device dev;
  MonotonicClock clock;
  auto cfg = std::make_unique<V4l2Config>();
  cfg->set_device(o.device.c_str());
  auto cam = std::make_unique<V4l2Camera>(dev, clock, log, *cfg);
  if (!cam->probe().ok()) return 1;
  for (uint16_t i = 0; i < cam->offer().n_formats; ++i) {
    const uint32_t code = cam->offer().formats[i].fourcc;
    if (driver_supports(code)) std::printf("%s\n", fourcc_name(code).s);
  }
  return 0;
}

int cmd_capture(const Options& o) {
  prepare_vivid(o.device);
  StdoutLog log;
  KernelV4l2Device dev;
  MonotonicClock clock;
  auto cfg = make_config(o);
  auto cam = std::make_unique<V4l2Camera>(dev, clock, log, *cfg);
  const Status s = cam->start();
  check(s.ok(), "start", "%s", s.ok() ? "streaming" : cam->last_error());
  if (!s.ok()) return g_failures;
  capture_run(*cam, o, o.frames, "capture");
  // Stop and restart streaming.
  cam->stop();
  check(cam->status().state == hal::CameraState::closed && !dev.is_open(), "stop", "state %s",
        hal::camera_state_name(cam->status().state));
  const Status s2 = cam->start();
  check(s2.ok(), "restart", "%s", s2.ok() ? "streaming again" : cam->last_error());
  if (s2.ok()) capture_run(*cam, o, o.frames / 2 > 5 ? o.frames / 2 : 5, "restarted");
  const hal::CameraStatus st = cam->status();
  std::printf("SUMMARY %s: %u frames, %u stalls, %u corrupt, %u restarts\n", o.format.c_str(), st.frames, st.stalls,
              st.corrupt, st.restarts);
  return g_failures;
}

// A stalled stream on a real driver: vivid drops every buffer (its "Percentage of Dropped
// Buffers" control at 100), the driver must report Errc::timeout at once, restart the stream,
// and deliver again once vivid does.
int cmd_stall(const Options& o) {
  prepare_vivid(o.device);
  StdoutLog log;
  KernelV4l2Device dev;
  MonotonicClock clock;
  auto cfg = make_config(o);
  cfg->stall_timeout_ms = 300;
  auto cam = std::make_unique<V4l2Camera>(dev, clock, log, *cfg);
  if (Status s = cam->start(); !s.ok()) {
    check(false, "stall start", "%s", cam->last_error());
    return g_failures;
  }
  auto f = std::make_unique<hal::CapturedFrame>();
  int before = 0;
  for (int i = 0; i < 20 && before < 5; ++i)
    if (cam->next_frame(*f, -1).ok()) ++before;
  check(before == 5, "streaming before the stall", "%d frames", before);
  check(set_vivid_control(o.device, "Percentage of Dropped Buffers", 100), "vivid drops every buffer", "control set to 100%%");
  // Buffers already filled may still arrive; then the stream goes silent.
  Status s{};
  int drained = 0;
  int64_t t_wait = 0;
  for (int i = 0; i < 20; ++i) {
    const int64_t t = clock.now_us();
    s = cam->next_frame(*f, -1);
    t_wait = clock.now_us() - t;
    if (s.code == Errc::timeout) break;
    ++drained;
  }
  check(s.code == Errc::timeout && cam->status().state == hal::CameraState::stalled && t_wait < 450'000,
        "stall reported", "next_frame -> %s after %.0f ms (timeout %d ms, %d buffered frames drained), state %s",
        errc_name(s.code), static_cast<double>(t_wait) / 1e3, cfg->stall_timeout_ms, drained,
        hal::camera_state_name(cam->status().state));
  for (int i = 0; i < 2; ++i) (void)cam->next_frame(*f, -1);  // restarts, still stalled
  check(set_vivid_control(o.device, "Percentage of Dropped Buffers", 0), "vivid delivers again", "control set to 0%%");
  int after = 0;
  for (int i = 0; i < 30 && after < 5; ++i)
    if (cam->next_frame(*f, -1).ok()) ++after;
  check(after == 5 && cam->status().state == hal::CameraState::streaming, "recovered from the stall",
        "%d frames, %u stalls, %u restarts (%u stream restarts, %u reopens)", after, cam->status().stalls,
        cam->status().restarts, cam->counters().stream_restarts, cam->counters().reopens);
  cam->stop();
  return g_failures;
}

int cmd_unplug(const Options& o) {
  prepare_vivid(o.device);
  StdoutLog log;
  log.threshold = hal::LogLevel::debug;  // show every reopen attempt in the test log
  KernelV4l2Device dev;
  MonotonicClock clock;
  auto cfg = make_config(o);
  cfg->backoff_initial_us = 100'000;
  cfg->backoff_max_us = 800'000;
  auto cam = std::make_unique<V4l2Camera>(dev, clock, log, *cfg);
  if (Status s = cam->start(); !s.ok()) {
    check(false, "unplug start", "%s", cam->last_error());
    return g_failures;
  }
  auto f = std::make_unique<hal::CapturedFrame>();
  int before = 0;
  for (int i = 0; i < 30 && before < 10; ++i)
    if (cam->next_frame(*f, -1).ok()) ++before;
  check(before == 10, "streaming before the unplug", "%d frames", before);

  std::printf("RUN %s\n", o.unplug.c_str());
  std::fflush(stdout);
  const int unplug_rc = std::system(o.unplug.c_str());
  // The driver must notice at once: within a few frames' time it reports no_device.
  Status s{};
  const int64_t t0 = clock.now_us();
  while (clock.now_us() - t0 < 5'000'000) {
    s = cam->next_frame(*f, -1);
    if (s.code == Errc::no_device) break;
  }
  const double noticed_ms = static_cast<double>(clock.now_us() - t0) / 1e3;
  check(s.code == Errc::no_device && cam->status().state == hal::CameraState::lost, "loss reported",
        "unplug command exit %d; next_frame -> %s (errno %d), state %s after %.0f ms", unplug_rc, errc_name(s.code),
        s.sys_errno, hal::camera_state_name(cam->status().state), noticed_ms);
  check(!dev.is_open(), "device released", "the driver closed its descriptor and mappings");
  if (!o.unload.empty()) {
    // Only possible once the driver has let go of the device (an open node pins the module).
    std::printf("RUN %s\n", o.unload.c_str());
    std::fflush(stdout);
    const int unload_rc = std::system(o.unload.c_str());
    check(unload_rc == 0, "module unloaded", "unload command exit %d", unload_rc);
  }

  // While the module is gone, reopen attempts fail quietly with backoff.
  const uint32_t fails0 = cam->counters().open_failures;
  const int64_t t1 = clock.now_us();
  while (clock.now_us() - t1 < 1'500'000) (void)cam->next_frame(*f, 200);
  check(cam->status().state == hal::CameraState::lost, "still lost while unloaded", "%u reopen attempts in 1.5 s",
        cam->counters().open_failures - fails0);

  std::printf("RUN %s\n", o.replug.c_str());
  std::fflush(stdout);
  const int replug_rc = std::system(o.replug.c_str());
  prepare_vivid(o.device);  // a new vivid instance starts with its default controls
  int after = 0;
  const int64_t t2 = clock.now_us();
  char why[256] = {};
  bool pattern_ok = false;
  while (clock.now_us() - t2 < 10'000'000 && after < 10) {
    if (cam->next_frame(*f, -1).ok()) {
      ++after;
      if (after == 1) std::printf("  first frame after %.0f ms\n", static_cast<double>(clock.now_us() - t2) / 1e3);
      if (after == 10) {
        pattern_ok = pattern_matches(f->frame, cam->stream().fourcc, why, sizeof why);
      }
    }
  }
  check(after == 10 && cam->status().state == hal::CameraState::streaming, "recovered after reload",
        "replug command exit %d; %d frames, state %s, %u reopens, %u restarts", replug_rc, after,
        hal::camera_state_name(cam->status().state), cam->counters().reopens, cam->status().restarts);
  check(pattern_ok, "pattern after reload", "%s", why);
  cam->stop();
  return g_failures;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: lrnav_v4l2_vm_check formats|capture|stall|unplug [options]\n");
    return 2;
  }
  Options o;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string k = argv[i], v = argv[i + 1];
    if (k == "--device") o.device = v;
    else if (k == "--format") o.format = v;
    else if (k == "--frames") o.frames = std::atoi(v.c_str());
    else if (k == "--fps") o.fps = std::atof(v.c_str());
    else if (k == "--unplug") o.unplug = v;
    else if (k == "--replug") o.replug = v;
    else if (k == "--unload") o.unload = v;
    else if (k == "--size") {
      if (std::sscanf(v.c_str(), "%ux%u", &o.width, &o.height) != 2) return 2;
    } else {
      std::fprintf(stderr, "unknown option %s\n", k.c_str());
      return 2;
    }
  }
  const std::string mode = argv[1];
  if (mode == "formats") return cmd_formats(o);
  if (mode == "capture") return cmd_capture(o);
  if (mode == "unplug") return cmd_unplug(o);
  if (mode == "stall") return cmd_stall(o);
  std::fprintf(stderr, "unknown mode %s\n", mode.c_str());
  return 2;
}
