// SPDX-License-Identifier: MIT
// lrnav camera --device /dev/videoN: what a V4L2 device offers (formats, sizes, frame rates)
// and what the driver would choose from it.
#include <cstdio>
#include <memory>

#include "drivers/v4l2/fourcc.h"
#include "drivers/v4l2/mjpeg_decoder.h"
#include "drivers/v4l2/kernel_v4l2_device.h"
#include "drivers/v4l2/monotonic_clock.h"
#include "firmware/camera_options.h"
#include "firmware/commands.h"

namespace lrnav::fw {

namespace {

void print_rates(FILE* out, const v4l2::DeviceOffer& o, const v4l2::SizeOffer& s) {
  if (s.n_intervals == 0) {
    std::fprintf(out, "  (no frame rates listed)");
    return;
  }
  std::fprintf(out, " ");
  for (uint16_t i = 0; i < s.n_intervals; ++i) {
    const v4l2::Fraction f = o.intervals[s.first_interval + i];
    if (f.num == 0) continue;
    std::fprintf(out, "%s%.4g", i ? ", " : " ", static_cast<double>(f.den) / f.num);
  }
  std::fprintf(out, " fps");
}

}  // namespace

int cmd_camera(int argc, char** argv) {
  Args a("camera", "--device /dev/videoN [options]");
  declare_camera_options(a, "30");
  if (!a.parse(argc, argv)) return a.help_requested() ? 0 : 2;
  if (!a.positional().empty()) {
    std::fprintf(stderr, "lrnav camera: unexpected argument '%s'\n", a.positional()[0].c_str());
    return 2;
  }
  auto cfg = std::make_unique<v4l2::V4l2Config>();
  if (!read_camera_options(a, "camera", *cfg)) return 2;

  StderrLog log;
  log.threshold = hal::LogLevel::debug;  // every driver message, as before
  v4l2::KernelV4l2Device dev;
  v4l2::MonotonicClock clock;
  auto cam = std::make_unique<v4l2::V4l2Camera>(dev, clock, log, *cfg);
  if (Status s = cam->probe(); !s.ok()) return 1;  // the driver logged why, naming the device
  return print_camera_report(*cam, stdout);
}

int print_camera_report(const v4l2::V4l2Camera& cam, FILE* out) {
  const v4l2::V4l2Config* cfg = &cam.config();
  const v4l2::DeviceOffer& o = cam.offer();
  std::fprintf(out, "device:  %s\ndriver:  %s\ncard:    %s\nbus:     %s\ncaps:    0x%08x\n", cfg->device, o.driver, o.card,
              o.bus_info, o.capabilities);
  std::fprintf(out, "formats: %u\n", o.n_formats);
  for (uint16_t i = 0; i < o.n_formats; ++i) {
    const v4l2::FormatOffer& f = o.formats[i];
    std::fprintf(out, "  %s  %-28s%s%s  %s\n", v4l2::fourcc_name(f.fourcc).s, f.description,
                (f.flags & V4L2_FMT_FLAG_COMPRESSED) ? " compressed" : "",
                (f.flags & V4L2_FMT_FLAG_EMULATED) ? " emulated" : "",
                v4l2::driver_supports(f.fourcc) ? "[usable by lrnav]" : "[not decoded by lrnav]");
    for (uint16_t k = 0; k < f.n_sizes; ++k) {
      const v4l2::SizeOffer& s = o.sizes[f.first_size + k];
      if (s.stepwise)
        std::fprintf(out, "      %ux%u to %ux%u step %ux%u", s.width, s.height, s.max_width, s.max_height, s.step_width,
                    s.step_height);
      else
        std::fprintf(out, "      %ux%u", s.width, s.height);
      print_rates(out, o, s);
      std::fprintf(out, "\n");
    }
  }
  if (o.truncated) std::fprintf(out, "  (list truncated: the device offers more than lrnav keeps)\n");

  Result<v4l2::FormatChoice> c = v4l2::choose_format(o, cfg->request);
  char prefs[64];
  v4l2::describe_preferences(cfg->request, prefs, sizeof prefs);
  if (!c.ok()) {
    std::fprintf(out, "choice:  none: nothing offered matches %s at >= %ux%u\n", prefs, cfg->request.min_width,
                cfg->request.min_height);
    return 1;
  }
  std::fprintf(out, "choice:  %s %ux%u", v4l2::fourcc_name(c->fourcc).s, c->width, c->height);
  if (c->interval.num != 0)
    std::fprintf(out, " at %.4g fps", static_cast<double>(c->interval.den) / c->interval.num);
  else
    std::fprintf(out, " at the device's rate");
  if (v4l2::is_jpeg(c->fourcc)) {
    Result<v4l2::ScaleFactor> sc = v4l2::MjpegDecoder::scale_for(static_cast<int>(c->width), static_cast<int>(c->height),
                                                                 NavFrame::kWidth, NavFrame::kHeight);
    if (sc.ok())
      std::fprintf(out, ", decoded at %d/%d scale (%dx%d)", sc->num, sc->den, v4l2::scaled(static_cast<int>(c->width), *sc),
                  v4l2::scaled(static_cast<int>(c->height), *sc));
  }
  std::fprintf(out, " -> %dx%d frames (preferences %s, size %ux%u, %.4g fps)\n", NavFrame::kWidth, NavFrame::kHeight, prefs,
              cfg->request.width, cfg->request.height, cfg->request.fps);
  return 0;
}

}  // namespace lrnav::fw
