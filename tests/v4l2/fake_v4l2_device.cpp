// SPDX-License-Identifier: MIT
#include "tests/v4l2/fake_v4l2_device.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "drivers/v4l2/fourcc.h"

namespace lrnav::v4l2::testing {

FakeFormat make_format(uint32_t fourcc, std::vector<std::pair<uint32_t, uint32_t>> sizes,
                       std::vector<Fraction> intervals) {
  FakeFormat f;
  f.fourcc = fourcc;
  f.description = fourcc_name(fourcc).s;
  f.flags = is_jpeg(fourcc) ? V4L2_FMT_FLAG_COMPRESSED : 0;
  f.sizes = std::move(sizes);
  f.intervals = std::move(intervals);
  return f;
}

Status FakeV4l2Device::check() const {
  if (!open_) return Status{Errc::bad_state, EBADF};
  if (!present) return Status{Errc::no_device, ENODEV};
  return {};
}

const FakeFormat* FakeV4l2Device::find(uint32_t fourcc) const {
  for (const FakeFormat& f : formats)
    if (f.fourcc == fourcc) return &f;
  return nullptr;
}

Status FakeV4l2Device::open(const char*) {
  if (!present) return Status{Errc::no_device, ENOENT};
  open_ = true;
  ++opens;
  return {};
}

void FakeV4l2Device::close() {
  if (open_) ++closes;
  open_ = false;
  streaming = false;
  queued_.clear();
  buffers_.clear();
  mapped_.clear();
}

Status FakeV4l2Device::query_capability(v4l2_capability& cap) {
  if (Status s = check(); !s.ok()) return s;
  cap = v4l2_capability{};
  std::snprintf(reinterpret_cast<char*>(cap.driver), sizeof cap.driver, "fake");
  std::snprintf(reinterpret_cast<char*>(cap.card), sizeof cap.card, "%s", card.c_str());
  std::snprintf(reinterpret_cast<char*>(cap.bus_info), sizeof cap.bus_info, "test:0");
  cap.capabilities = caps | V4L2_CAP_DEVICE_CAPS;
  cap.device_caps = caps;
  return {};
}

Status FakeV4l2Device::enum_format(v4l2_fmtdesc& d) {
  if (Status s = check(); !s.ok()) return s;
  if (d.index >= formats.size()) return Status{Errc::not_supported, EINVAL};
  const FakeFormat& f = formats[d.index];
  d.pixelformat = f.fourcc;
  d.flags = f.flags;
  std::snprintf(reinterpret_cast<char*>(d.description), sizeof d.description, "%s", f.description.c_str());
  return {};
}

Status FakeV4l2Device::enum_frame_size(v4l2_frmsizeenum& fs) {
  if (Status s = check(); !s.ok()) return s;
  const FakeFormat* f = find(fs.pixel_format);
  if (!f || fs.index >= f->sizes.size()) return Status{Errc::not_supported, EINVAL};
  fs.type = V4L2_FRMSIZE_TYPE_DISCRETE;
  fs.discrete.width = f->sizes[fs.index].first;
  fs.discrete.height = f->sizes[fs.index].second;
  return {};
}

Status FakeV4l2Device::enum_frame_interval(v4l2_frmivalenum& iv) {
  if (Status s = check(); !s.ok()) return s;
  const FakeFormat* f = find(iv.pixel_format);
  if (!f || iv.index >= f->intervals.size()) return Status{Errc::not_supported, EINVAL};
  iv.type = V4L2_FRMIVAL_TYPE_DISCRETE;
  iv.discrete.numerator = f->intervals[iv.index].num;
  iv.discrete.denominator = f->intervals[iv.index].den;
  return {};
}

Status FakeV4l2Device::set_format(v4l2_format& fmt) {
  if (Status s = check(); !s.ok()) return s;
  if (streaming || !buffers_.empty()) return Status{Errc::busy, EBUSY};
  const FakeFormat* f = find(fmt.fmt.pix.pixelformat);
  if (!f) f = &formats.front();  // like the kernel: an unknown format becomes the default
  v4l2_pix_format& p = fmt.fmt.pix;
  p.pixelformat = f->fourcc;
  // The nearest offered size.
  uint32_t bw = f->sizes.front().first, bh = f->sizes.front().second;
  long best = -1;
  for (auto [w, h] : f->sizes) {
    const long c = std::labs(static_cast<long>(w) - p.width) + std::labs(static_cast<long>(h) - p.height);
    if (best < 0 || c < best) {
      best = c;
      bw = w;
      bh = h;
    }
  }
  p.width = bw;
  p.height = bh;
  p.field = V4L2_FIELD_NONE;
  if (is_jpeg(f->fourcc)) {
    p.bytesperline = 0;
    p.sizeimage = bw * bh + 4096;
  } else {
    const uint32_t bpp = f->fourcc == kFourccYuyv ? 2 : 1;
    p.bytesperline = bw * bpp + bytesperline_pad;
    p.sizeimage = p.bytesperline * bh;
  }
  current = p;
  return {};
}

Status FakeV4l2Device::get_stream_parm(v4l2_streamparm& parm) {
  if (Status s = check(); !s.ok()) return s;
  parm.parm.capture.capability = V4L2_CAP_TIMEPERFRAME;
  parm.parm.capture.timeperframe.numerator = current_interval.num;
  parm.parm.capture.timeperframe.denominator = current_interval.den;
  return {};
}

Status FakeV4l2Device::set_stream_parm(v4l2_streamparm& parm) {
  if (Status s = check(); !s.ok()) return s;
  ++s_parms;
  current_interval = {parm.parm.capture.timeperframe.numerator, parm.parm.capture.timeperframe.denominator};
  return {};
}

Status FakeV4l2Device::request_buffers(v4l2_requestbuffers& req) {
  if (req.count == 0) {  // freeing works even on a disconnected device
    if (!open_) return Status{Errc::bad_state, EBADF};
    buffers_.clear();
    mapped_.clear();
    queued_.clear();
    return {};
  }
  if (Status s = check(); !s.ok()) return s;
  requested_buffers = req.count;
  if (req.count > max_buffers) req.count = max_buffers;
  buffers_.assign(req.count, std::vector<uint8_t>(current.sizeimage));
  mapped_.assign(req.count, false);
  queued_.clear();
  return {};
}

Status FakeV4l2Device::query_buffer(v4l2_buffer& b) {
  if (Status s = check(); !s.ok()) return s;
  if (b.index >= buffers_.size()) return Status{Errc::not_supported, EINVAL};
  b.length = static_cast<uint32_t>(buffers_[b.index].size());
  b.m.offset = b.index * 0x100000u;
  return {};
}

Status FakeV4l2Device::map_buffer(uint32_t index, uint32_t, uint32_t) {
  if (Status s = check(); !s.ok()) return s;
  if (index >= buffers_.size()) return Status{Errc::not_supported, EINVAL};
  mapped_[index] = true;
  return {};
}

void FakeV4l2Device::unmap_buffers() { mapped_.assign(mapped_.size(), false); }

const uint8_t* FakeV4l2Device::buffer_data(uint32_t index) const {
  return index < buffers_.size() && mapped_[index] ? buffers_[index].data() : nullptr;
}

size_t FakeV4l2Device::buffer_length(uint32_t index) const {
  return index < buffers_.size() && mapped_[index] ? buffers_[index].size() : 0;
}

Status FakeV4l2Device::queue_buffer(v4l2_buffer& b) {
  if (Status s = check(); !s.ok()) return s;
  if (b.index >= buffers_.size()) return Status{Errc::not_supported, EINVAL};
  for (uint32_t q : queued_)
    if (q == b.index) return Status{Errc::not_supported, EINVAL};
  queued_.push_back(b.index);
  ++qbufs;
  return {};
}

Status FakeV4l2Device::dequeue_buffer(v4l2_buffer& b) {
  if (Status s = check(); !s.ok()) return s;
  if (!streaming) return Status{Errc::not_supported, EINVAL};
  if (queued_.empty()) return Status{Errc::busy, EAGAIN};
  const uint32_t i = queued_.front();
  queued_.pop_front();
  ++dqbufs;
  b.index = i;
  std::vector<uint8_t>& buf = buffers_[i];
  const size_t used = generator ? generator(current, sequence, buf.data(), buf.size())
                                : fill_default(current, sequence, buf.data(), buf.size());
  b.bytesused = static_cast<uint32_t>(used);
  b.sequence = sequence;
  b.flags = V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  if (!error_flags.empty()) {
    if (error_flags.front()) b.flags |= V4L2_BUF_FLAG_ERROR;
    error_flags.pop_front();
  }
  const int64_t t_us = 1'000'000 + static_cast<int64_t>(sequence) * 33'333;
  b.timestamp.tv_sec = t_us / 1'000'000;
  b.timestamp.tv_usec = t_us % 1'000'000;
  ++sequence;
  return {};
}

Status FakeV4l2Device::stream_on() {
  if (Status s = check(); !s.ok()) return s;
  if (buffers_.empty()) return Status{Errc::not_supported, EINVAL};
  streaming = true;
  ++stream_ons;
  return {};
}

Status FakeV4l2Device::stream_off() {
  if (Status s = check(); !s.ok()) return s;
  streaming = false;
  queued_.clear();  // STREAMOFF returns every buffer to the application
  ++stream_offs;
  return {};
}

Status FakeV4l2Device::wait_readable(int32_t timeout_ms) {
  if (Status s = check(); !s.ok()) {
    if (s.code == Errc::no_device) return Status{Errc::disconnected, 0};  // POLLERR|POLLHUP
    return s;
  }
  const bool silent = stalls > 0 || (streaming && queued_.empty());
  if (silent) {
    if (stalls > 0) --stalls;
    if (clock != nullptr) clock->advance_us(static_cast<int64_t>(timeout_ms) * 1000);
    return Status{Errc::timeout, 0};
  }
  if (!streaming) return Status{Errc::disconnected, 0};
  return {};
}

size_t FakeV4l2Device::fill_default(const v4l2_pix_format& fmt, uint32_t, uint8_t* dst, size_t cap) {
  const uint32_t step = fmt.pixelformat == kFourccYuyv ? 2 : 1;
  const size_t need = static_cast<size_t>(fmt.bytesperline) * fmt.height;
  if (need > cap) return 0;
  std::memset(dst, 0xEE, need);  // padding bytes must never be sampled
  for (uint32_t y = 0; y < fmt.height; ++y) {
    uint8_t* row = dst + static_cast<size_t>(y) * fmt.bytesperline;
    for (uint32_t x = 0; x < fmt.width; ++x) {
      row[x * step] = static_cast<uint8_t>((x + 2 * y) & 0xffu);
      if (step == 2) row[x * step + 1] = 0x80;
    }
  }
  return need;
}

}  // namespace lrnav::v4l2::testing
