// SPDX-License-Identifier: MIT
#include "drivers/v4l2/device_offer.h"

#include <cstdio>
#include <cstring>

#include "drivers/v4l2/fourcc.h"
#include "drivers/v4l2/v4l2_device.h"

namespace lrnav::v4l2 {

void DeviceOffer::clear() {
  driver[0] = card[0] = bus_info[0] = '\0';
  capabilities = 0;
  n_formats = n_sizes = n_intervals = 0;
  truncated = false;
}

const FormatOffer* DeviceOffer::find(uint32_t code) const {
  for (uint16_t i = 0; i < n_formats; ++i)
    if (formats[i].fourcc == code) return &formats[i];
  return nullptr;
}

bool is_streaming_capture(uint32_t caps) {
  return (caps & V4L2_CAP_VIDEO_CAPTURE) != 0 && (caps & V4L2_CAP_STREAMING) != 0;
}

namespace {

template <size_t N, size_t M>
void copy_text(char (&dst)[N], const uint8_t (&src)[M]) {
  static_assert(N > 0);
  size_t i = 0;
  for (; i + 1 < N && i < M && src[i] != 0; ++i) dst[i] = static_cast<char>(src[i]);
  dst[i] = '\0';
}

// Bounded: a device that never ends its list gets cut at the pool size.
void enumerate_intervals(V4l2Device& dev, DeviceOffer& offer, uint32_t code, SizeOffer& size) {
  size.first_interval = offer.n_intervals;
  for (uint32_t i = 0; i < DeviceOffer::kMaxIntervals; ++i) {
    v4l2_frmivalenum iv{};
    iv.index = i;
    iv.pixel_format = code;
    iv.width = size.width;
    iv.height = size.height;
    if (!dev.enum_frame_interval(iv).ok()) return;
    if (offer.n_intervals >= DeviceOffer::kMaxIntervals) {
      offer.truncated = true;
      return;
    }
    Fraction f{};
    if (iv.type == V4L2_FRMIVAL_TYPE_DISCRETE) {
      f = {iv.discrete.numerator, iv.discrete.denominator};
    } else {
      f = {iv.stepwise.min.numerator, iv.stepwise.min.denominator};  // fastest rate of the range
    }
    offer.intervals[offer.n_intervals++] = f;
    ++size.n_intervals;
    if (iv.type != V4L2_FRMIVAL_TYPE_DISCRETE) return;
  }
}

void enumerate_sizes(V4l2Device& dev, DeviceOffer& offer, FormatOffer& fmt) {
  fmt.first_size = offer.n_sizes;
  for (uint32_t i = 0; i < DeviceOffer::kMaxSizes; ++i) {
    v4l2_frmsizeenum fs{};
    fs.index = i;
    fs.pixel_format = fmt.fourcc;
    if (!dev.enum_frame_size(fs).ok()) return;
    if (offer.n_sizes >= DeviceOffer::kMaxSizes) {
      offer.truncated = true;
      return;
    }
    SizeOffer& s = offer.sizes[offer.n_sizes];
    s = SizeOffer{};
    if (fs.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
      s.width = fs.discrete.width;
      s.height = fs.discrete.height;
    } else {
      s.stepwise = true;
      s.width = fs.stepwise.min_width;
      s.height = fs.stepwise.min_height;
      s.max_width = fs.stepwise.max_width;
      s.max_height = fs.stepwise.max_height;
      s.step_width = fs.type == V4L2_FRMSIZE_TYPE_CONTINUOUS ? 1 : fs.stepwise.step_width;
      s.step_height = fs.type == V4L2_FRMSIZE_TYPE_CONTINUOUS ? 1 : fs.stepwise.step_height;
    }
    ++offer.n_sizes;
    ++fmt.n_sizes;
    // Intervals of a range are listed for its largest size (what a preference would pick).
    SizeOffer probe = s;
    if (s.stepwise) {
      probe.width = s.max_width;
      probe.height = s.max_height;
    }
    enumerate_intervals(dev, offer, fmt.fourcc, probe);
    s.first_interval = probe.first_interval;
    s.n_intervals = probe.n_intervals;
    if (s.stepwise) return;  // a range is reported once, at index 0
  }
}

}  // namespace

Status enumerate_device(V4l2Device& dev, DeviceOffer& offer) {
  offer.clear();
  v4l2_capability cap{};
  if (Status s = dev.query_capability(cap); !s.ok()) return s;
  copy_text(offer.driver, cap.driver);
  copy_text(offer.card, cap.card);
  copy_text(offer.bus_info, cap.bus_info);
  offer.capabilities = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
  if (!is_streaming_capture(offer.capabilities)) return {};
  for (uint32_t i = 0; i < DeviceOffer::kMaxFormats + 1; ++i) {
    v4l2_fmtdesc d{};
    d.index = i;
    d.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    const Status s = dev.enum_format(d);
    if (!s.ok()) {
      // EINVAL ends the list; anything else is a real failure of the device.
      if (s.code == Errc::not_supported) return {};
      return s;
    }
    if (offer.n_formats >= DeviceOffer::kMaxFormats) {
      offer.truncated = true;
      return {};
    }
    FormatOffer& f = offer.formats[offer.n_formats++];
    f = FormatOffer{};
    f.fourcc = d.pixelformat;
    f.flags = d.flags;
    copy_text(f.description, d.description);
    enumerate_sizes(dev, offer, f);
  }
  return {};
}

void describe_formats(const DeviceOffer& offer, char* buf, size_t size, int max_sizes) {
  if (size == 0) return;
  size_t len = std::strlen(buf);
  auto put = [&](const char* fmt, auto... a) {
    if (len + 1 >= size) return;
    const int n = std::snprintf(buf + len, size - len, fmt, a...);
    if (n > 0) len += static_cast<size_t>(n) < size - len ? static_cast<size_t>(n) : size - len - 1;
  };
  if (offer.n_formats == 0) put("%s", "no capture formats");
  for (uint16_t i = 0; i < offer.n_formats; ++i) {
    const FormatOffer& f = offer.formats[i];
    put("%s%s", i ? "; " : "", fourcc_name(f.fourcc).s);
    for (uint16_t k = 0; k < f.n_sizes && k < max_sizes; ++k) {
      const SizeOffer& s = offer.sizes[f.first_size + k];
      if (s.stepwise)
        put(" %ux%u-%ux%u", s.width, s.height, s.max_width, s.max_height);
      else
        put(" %ux%u", s.width, s.height);
    }
    if (f.n_sizes > max_sizes) put(" (+%d sizes)", f.n_sizes - max_sizes);
  }
}

}  // namespace lrnav::v4l2
