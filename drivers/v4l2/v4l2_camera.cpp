// SPDX-License-Identifier: MIT
#include "drivers/v4l2/v4l2_camera.h"

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "drivers/v4l2/errno_status.h"
#include "drivers/v4l2/fourcc.h"

namespace lrnav::v4l2 {

namespace {
constexpr const char* kLog = "v4l2";
}

bool V4l2Config::set_device(const char* path) {
  if (path == nullptr || std::strlen(path) >= sizeof device || path[0] == '\0') return false;
  std::snprintf(device, sizeof device, "%s", path);
  return true;
}

V4l2Camera::V4l2Camera(V4l2Device& dev, hal::Clock& clock, hal::Log& log, const V4l2Config& cfg)
    : dev_(dev), clock_(clock), log_(log), cfg_(cfg), backoff_(cfg.backoff_initial_us, cfg.backoff_max_us) {}

V4l2Camera::~V4l2Camera() { stop(); }

void V4l2Camera::fail_message(hal::LogLevel level, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  std::vsnprintf(error_, sizeof error_, fmt, ap);
  va_end(ap);
  if (quiet_) level = hal::LogLevel::debug;
  if (static_cast<uint8_t>(level) <= static_cast<uint8_t>(log_.threshold)) log_.write(level, kLog, error_);
}

void V4l2Camera::set_state(hal::CameraState s) {
  if (status_.state == s) return;
  hal::logf(log_, hal::LogLevel::debug, kLog, "%s: %s -> %s", cfg_.device, hal::camera_state_name(status_.state),
            hal::camera_state_name(s));
  status_.state = s;
}

Status V4l2Camera::on_failed(Status why) {
  close_device();
  last_failure_ = why;
  status_.last_errno = why.sys_errno;
  set_state(hal::CameraState::failed);
  return why;
}

void V4l2Camera::close_device() {
  if (streaming_) {
    (void)dev_.stream_off();
    streaming_ = false;
  }
  if (dev_.is_open() && stream_.n_buffers > 0) {
    // Unmap first, then give the kernel's buffers back (REQBUFS 0) before closing.
    dev_.unmap_buffers();
    v4l2_requestbuffers req{};
    req.count = 0;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    (void)dev_.request_buffers(req);
  }
  stream_.n_buffers = 0;
  dev_.close();
}

Status V4l2Camera::open_and_enumerate() {
  if (Status s = dev_.open(cfg_.device); !s.ok()) {
    ++counters_.open_failures;
    status_.last_errno = s.sys_errno;
    fail_message(hal::LogLevel::error, "cannot open %s: %s%s", cfg_.device, status_text(s),
                 s.code == Errc::no_device ? " (is the camera plugged in? see 'ls /dev/video*')" : "");
    return s;
  }
  if (Status s = enumerate_device(dev_, offer_); !s.ok()) {
    status_.last_errno = s.sys_errno;
    if (s.sys_errno == ENOTTY) {
      fail_message(hal::LogLevel::error, "%s is not a V4L2 device (VIDIOC_QUERYCAP: %s)", cfg_.device, status_text(s));
      dev_.close();
      return Status{Errc::not_supported, s.sys_errno};
    }
    fail_message(hal::LogLevel::error, "%s: cannot query capabilities/formats: %s", cfg_.device, status_text(s));
    dev_.close();
    return s;
  }
  if (!is_streaming_capture(offer_.capabilities)) {
    fail_message(hal::LogLevel::error,
                 "%s is not a video capture device with streaming I/O (driver '%s', card '%s', capabilities "
                 "0x%08x: needs VIDEO_CAPTURE 0x%08x and STREAMING 0x%08x)",
                 cfg_.device, offer_.driver, offer_.card, offer_.capabilities, V4L2_CAP_VIDEO_CAPTURE,
                 V4L2_CAP_STREAMING);
    dev_.close();
    return Status{Errc::not_supported, 0};
  }
  return {};
}

Status V4l2Camera::probe() {
  if (streaming_ || dev_.is_open()) return Errc::bad_state;
  Status s = open_and_enumerate();
  dev_.close();
  return s;
}

Status V4l2Camera::configure_format() {
  Result<FormatChoice> choice = choose_format(offer_, cfg_.request);
  if (choice.status().code == Errc::invalid_argument) {
    fail_message(hal::LogLevel::error, "%s: invalid format request (%d formats, %ux%u, %.3g fps)", cfg_.device,
                 cfg_.request.n_formats, cfg_.request.width, cfg_.request.height, cfg_.request.fps);
    return choice.status();
  }
  if (!choice.ok()) {
    char prefs[64];
    describe_preferences(cfg_.request, prefs, sizeof prefs);
    char offered[768] = {};
    describe_formats(offer_, offered, sizeof offered, 3);
    fail_message(hal::LogLevel::error, "%s ('%s'): no acceptable format: the driver takes %s at >= %ux%u; the device offers: %s",
                 cfg_.device, offer_.card, prefs, cfg_.request.min_width, cfg_.request.min_height, offered);
    return Status{Errc::not_supported, 0};
  }
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.pixelformat = choice->fourcc;
  fmt.fmt.pix.width = choice->width;
  fmt.fmt.pix.height = choice->height;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (Status s = dev_.set_format(fmt); !s.ok()) {
    status_.last_errno = s.sys_errno;
    fail_message(hal::LogLevel::error, "%s: VIDIOC_S_FMT %s %ux%u failed: %s", cfg_.device,
                 fourcc_name(choice->fourcc).s, choice->width, choice->height, status_text(s));
    return s;
  }
  const v4l2_pix_format& p = fmt.fmt.pix;
  if (p.pixelformat != choice->fourcc || p.width < cfg_.request.min_width || p.height < cfg_.request.min_height) {
    fail_message(hal::LogLevel::error, "%s: asked for %s %ux%u, the device set %s %ux%u", cfg_.device,
                 fourcc_name(choice->fourcc).s, choice->width, choice->height, fourcc_name(p.pixelformat).s, p.width,
                 p.height);
    return Status{Errc::not_supported, 0};
  }
  stream_ = StreamInfo{};
  stream_.fourcc = p.pixelformat;
  stream_.width = p.width;
  stream_.height = p.height;
  stream_.bytesperline = p.bytesperline;
  stream_.sizeimage = p.sizeimage;
  stream_.colorspace = p.colorspace;
  stream_.ycbcr_enc = p.ycbcr_enc;
  stream_.quantization = p.quantization;

  // Frame rate: best effort (many devices have no TIMEPERFRAME), never a reason to fail.
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (dev_.get_stream_parm(parm).ok()) {
    if ((parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) && cfg_.request.fps > 0.0) {
      Fraction want = choice->interval;
      if (want.num == 0 || want.den == 0) want = {1000, static_cast<uint32_t>(cfg_.request.fps * 1000.0 + 0.5)};
      parm.parm.capture.timeperframe.numerator = want.num;
      parm.parm.capture.timeperframe.denominator = want.den;
      if (Status s = dev_.set_stream_parm(parm); !s.ok())
        hal::logf(log_, hal::LogLevel::warning, kLog, "%s: VIDIOC_S_PARM %u/%u s failed: %s; keeping the device's rate",
                  cfg_.device, want.num, want.den, status_text(s));
    }
    stream_.interval = {parm.parm.capture.timeperframe.numerator, parm.parm.capture.timeperframe.denominator};
  }

  if (Status s = extractor_.configure(stream_.fourcc, stream_.width, stream_.height, stream_.bytesperline, cfg_.mode,
                                      cfg_.keep_full);
      !s.ok()) {
    fail_message(hal::LogLevel::error, "%s: cannot prepare decoding of %s %ux%u (bytesperline %u): %s", cfg_.device,
                 fourcc_name(stream_.fourcc).s, stream_.width, stream_.height, stream_.bytesperline,
                 errc_name(s.code));
    return s.code == Errc::invalid_argument ? Status{Errc::not_supported, 0} : s;
  }
  stream_.jpeg_scale = extractor_.decoder().scale();
  return {};
}

Status V4l2Camera::setup_buffers() {
  v4l2_requestbuffers req{};
  const uint32_t want = cfg_.buffers < 2 ? 2 : (cfg_.buffers > kMaxBuffers ? kMaxBuffers : cfg_.buffers);
  req.count = want;
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (Status s = dev_.request_buffers(req); !s.ok()) {
    status_.last_errno = s.sys_errno;
    fail_message(hal::LogLevel::error, "%s: VIDIOC_REQBUFS %u mmap buffers failed: %s", cfg_.device, want,
                 status_text(s));
    return s.code == Errc::not_supported ? Status{Errc::not_supported, s.sys_errno} : s;
  }
  if (req.count < 2) {
    fail_message(hal::LogLevel::error, "%s: the device granted %u buffers, streaming needs at least 2", cfg_.device,
                 req.count);
    return Status{Errc::overflow, ENOMEM};
  }
  stream_.n_buffers = req.count > kMaxBuffers ? kMaxBuffers : req.count;
  for (uint32_t i = 0; i < stream_.n_buffers; ++i) {
    v4l2_buffer b{};
    b.index = i;
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (Status s = dev_.query_buffer(b); !s.ok()) {
      status_.last_errno = s.sys_errno;
      fail_message(hal::LogLevel::error, "%s: VIDIOC_QUERYBUF %u failed: %s", cfg_.device, i, status_text(s));
      return s;
    }
    if (Status s = dev_.map_buffer(i, b.m.offset, b.length); !s.ok()) {
      status_.last_errno = s.sys_errno;
      fail_message(hal::LogLevel::error, "%s: mmap of buffer %u (%u bytes) failed: %s", cfg_.device, i, b.length,
                   status_text(s));
      return s;
    }
  }
  return {};
}

Status V4l2Camera::queue_all() {
  for (uint32_t i = 0; i < stream_.n_buffers; ++i) {
    v4l2_buffer b{};
    b.index = i;
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    if (Status s = dev_.queue_buffer(b); !s.ok()) return s;
  }
  return {};
}

Status V4l2Camera::open_and_stream() {
  if (Status s = open_and_enumerate(); !s.ok()) return s;
  Status s = configure_format();
  if (s.ok()) s = setup_buffers();
  if (s.ok()) {
    if (Status q = queue_all(); !q.ok()) {
      status_.last_errno = q.sys_errno;
      fail_message(hal::LogLevel::error, "%s: VIDIOC_QBUF failed: %s", cfg_.device, status_text(q));
      s = q;
    }
  }
  if (s.ok()) {
    if (Status on = dev_.stream_on(); !on.ok()) {
      status_.last_errno = on.sys_errno;
      fail_message(hal::LogLevel::error, "%s: VIDIOC_STREAMON failed: %s", cfg_.device, status_text(on));
      s = on;
    } else {
      streaming_ = true;
    }
  }
  if (!s.ok()) {
    close_device();
    return s;
  }
  hal::logf(log_, hal::LogLevel::info, kLog, "%s ('%s'): streaming %s %ux%u, %u/%u s per frame, %u buffers%s", cfg_.device,
            offer_.card, fourcc_name(stream_.fourcc).s, stream_.width, stream_.height, stream_.interval.num,
            stream_.interval.den, stream_.n_buffers, is_jpeg(stream_.fourcc) ? ", JPEG decoded at reduced scale" : "");
  return {};
}

Status V4l2Camera::start() {
  if (status_.state == hal::CameraState::streaming || status_.state == hal::CameraState::stalled ||
      status_.state == hal::CameraState::lost)
    return {};
  error_[0] = '\0';
  Status s = open_and_stream();
  if (!s.ok()) {
    last_failure_ = s;
    // A missing device may appear later (the caller may start() again); a device that
    // cannot capture or offers nothing acceptable will not change by retrying.
    if (s.code == Errc::not_supported || s.code == Errc::invalid_argument) return on_failed(s);
    set_state(hal::CameraState::closed);
    return s;
  }
  counters_.consecutive_stalls = 0;
  backoff_.reset();
  set_state(hal::CameraState::streaming);
  return {};
}

void V4l2Camera::stop() {
  close_device();
  if (status_.state != hal::CameraState::failed) set_state(hal::CameraState::closed);
}

Status V4l2Camera::on_lost(Status why, const char* during) {
  status_.last_errno = why.sys_errno;
  fail_message(hal::LogLevel::error, "%s: device lost during %s (%s); reopening with backoff", cfg_.device, during,
               status_text(why));
  close_device();
  backoff_.reset();
  next_reopen_us_ = clock_.now_us() + backoff_.next_delay_us();
  set_state(hal::CameraState::lost);
  return Status{Errc::no_device, why.sys_errno};
}

Status V4l2Camera::restart_stream() {
  ++status_.restarts;
  ++counters_.stream_restarts;
  if (counters_.consecutive_stalls >= cfg_.stalls_before_reopen) {
    // Restarting the stream did not help: close and reopen the device.
    hal::logf(log_, hal::LogLevel::warning, kLog, "%s: %u stalls in a row, reopening the device", cfg_.device,
              counters_.consecutive_stalls);
    close_device();
    Status s = open_and_stream();
    if (!s.ok()) {
      if (s.code == Errc::no_device) return on_lost(s, "reopen after stalls");
      if (s.code == Errc::not_supported || s.code == Errc::invalid_argument) return on_failed(s);
      return s;  // stays stalled; tried again on the next call
    }
    counters_.consecutive_stalls = 0;
    set_state(hal::CameraState::streaming);
    return {};
  }
  Status s = dev_.stream_off();
  streaming_ = false;
  if (s.ok()) s = queue_all();
  if (s.ok()) s = dev_.stream_on();
  if (!s.ok()) {
    ++counters_.ioctl_failures;
    if (s.code == Errc::no_device) return on_lost(s, "stream restart");
    status_.last_errno = s.sys_errno;
    fail_message(hal::LogLevel::error, "%s: stream restart failed: %s", cfg_.device, status_text(s));
    return s;  // stays stalled
  }
  streaming_ = true;
  set_state(hal::CameraState::streaming);
  return {};
}

Status V4l2Camera::recover_lost(int64_t deadline_us) {
  const int64_t now = clock_.now_us();
  if (next_reopen_us_ > now) {
    if (next_reopen_us_ > deadline_us) {
      clock_.sleep_until_us(deadline_us);
      return Status{Errc::no_device, status_.last_errno};
    }
    clock_.sleep_until_us(next_reopen_us_);
  }
  // The loss was logged once (on_lost); failed attempts to reopen are logged at debug level.
  quiet_ = true;
  Status s = open_and_stream();
  quiet_ = false;
  if (!s.ok()) {
    const int64_t delay = backoff_.next_delay_us();
    next_reopen_us_ = clock_.now_us() + delay;
    hal::logf(log_, hal::LogLevel::debug, kLog, "%s: reopen failed (%s), next attempt in %lld ms", cfg_.device,
              status_text(s), static_cast<long long>(delay / 1000));
    return Status{Errc::no_device, s.sys_errno};
  }
  ++status_.restarts;
  ++counters_.reopens;
  counters_.consecutive_stalls = 0;
  backoff_.reset();
  hal::logf(log_, hal::LogLevel::notice, kLog, "%s: device back, streaming again (reopen %u)", cfg_.device,
            counters_.reopens);
  set_state(hal::CameraState::streaming);
  return {};
}

Status V4l2Camera::requeue(uint32_t index) {
  v4l2_buffer b{};
  b.index = index;
  b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  b.memory = V4L2_MEMORY_MMAP;
  return dev_.queue_buffer(b);
}

Status V4l2Camera::wait_and_dequeue(int64_t deadline_us, int32_t timeout_ms, bool just_reopened, v4l2_buffer& b) {
  // Bounded: spurious wake-ups (EAGAIN after POLLIN) are retried until the deadline.
  for (uint32_t pass = 0; pass < 64; ++pass) {
    const int64_t left_us = deadline_us - clock_.now_us();
    const int32_t left_ms = left_us > 0 ? static_cast<int32_t>((left_us + 999) / 1000) : 0;
    const Status w = dev_.wait_readable(left_ms);
    if (w.code == Errc::timeout) {
      // Reopened late in this call's wait: the new stream has not had its time yet.
      if (just_reopened) return Status{Errc::timeout, 0};
      ++status_.stalls;
      ++counters_.consecutive_stalls;
      status_.last_errno = 0;
      if (counters_.consecutive_stalls == 1)
        fail_message(hal::LogLevel::warning, "%s: no frame within %d ms (stall %u); restarting the stream", cfg_.device,
                     timeout_ms, status_.stalls);
      set_state(hal::CameraState::stalled);
      return Status{Errc::timeout, 0};
    }
    if (!w.ok() && w.code != Errc::disconnected) {
      ++counters_.ioctl_failures;
      if (w.code == Errc::no_device) return on_lost(w, "poll");
      fail_message(hal::LogLevel::error, "%s: poll failed: %s", cfg_.device, status_text(w));
      set_state(hal::CameraState::stalled);
      return w;
    }
    b = v4l2_buffer{};
    b.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    b.memory = V4L2_MEMORY_MMAP;
    const Status d = dev_.dequeue_buffer(b);
    if (d.ok()) {
      if (b.index < stream_.n_buffers) return {};
      ++counters_.ioctl_failures;  // an index we never mapped: ignore it
      continue;
    }
    if (d.code == Errc::no_device) return on_lost(d, "VIDIOC_DQBUF");
    if (d.code == Errc::busy && w.ok()) continue;
    ++counters_.ioctl_failures;
    status_.last_errno = d.sys_errno;
    // POLLERR with nothing to dequeue, or EIO: the stream is broken; restart it next call.
    fail_message(hal::LogLevel::error, "%s: VIDIOC_DQBUF failed: %s; restarting the stream", cfg_.device,
                 w.ok() ? status_text(d) : "poll reported an error");
    set_state(hal::CameraState::stalled);
    return Status{Errc::io, d.sys_errno};
  }
  ++status_.stalls;  // woken 64 times without a frame: as good as a stall
  ++counters_.consecutive_stalls;
  set_state(hal::CameraState::stalled);
  return Status{Errc::timeout, 0};
}

Status V4l2Camera::consume(const v4l2_buffer& b, hal::CapturedFrame& out) {
  Status x{};
  if (b.flags & V4L2_BUF_FLAG_ERROR) {
    ++counters_.buffer_errors;
    x = Errc::corrupt;
  } else {
    const size_t len = dev_.buffer_length(b.index);
    const size_t used = (b.bytesused == 0 || b.bytesused > len) ? len : b.bytesused;
    x = extractor_.extract(dev_.buffer_data(b.index), used, out.frame);
    if (x.code == Errc::corrupt) {
      ++status_.corrupt;
      if (!is_jpeg(stream_.fourcc)) {
        ++counters_.short_frames;
      } else if (status_.corrupt == 1 || status_.corrupt % 100 == 0) {
        hal::logf(log_, hal::LogLevel::warning, kLog, "%s: corrupt MJPEG frame skipped (%u so far): %s", cfg_.device,
                  status_.corrupt, extractor_.decoder().last_error());
      }
    }
  }
  if (x.ok()) {
    const bool monotonic = (b.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
    if (monotonic && (b.timestamp.tv_sec != 0 || b.timestamp.tv_usec != 0))
      out.t_us = static_cast<int64_t>(b.timestamp.tv_sec) * 1000000 + b.timestamp.tv_usec;
    else
      out.t_us = clock_.now_us();
    out.sequence = b.sequence;
    ++status_.frames;
    counters_.consecutive_stalls = 0;
  }
  if (Status q = requeue(b.index); !q.ok()) {
    ++counters_.ioctl_failures;
    if (q.code == Errc::no_device) {
      const Status lost = on_lost(q, "VIDIOC_QBUF");
      return x.ok() ? Status{} : lost;  // a good frame is still delivered; the loss shows next call
    }
    // One buffer fewer in the ring; the stream goes on with the others (a stall restarts all).
    fail_message(hal::LogLevel::error, "%s: VIDIOC_QBUF %u failed: %s", cfg_.device, b.index, status_text(q));
  }
  return x;
}

Status V4l2Camera::next_frame(hal::CapturedFrame& out, int32_t timeout_ms) {
  if (timeout_ms < 0) timeout_ms = cfg_.stall_timeout_ms;
  const int64_t deadline = clock_.now_us() + static_cast<int64_t>(timeout_ms) * 1000;
  bool just_reopened = false;
  switch (status_.state) {
    case hal::CameraState::closed: return Errc::bad_state;
    case hal::CameraState::failed: return last_failure_;
    case hal::CameraState::lost:
      if (Status s = recover_lost(deadline); !s.ok()) return s;
      just_reopened = true;
      break;
    case hal::CameraState::stalled:
      if (Status s = restart_stream(); !s.ok()) return s;
      break;
    case hal::CameraState::streaming: break;
  }
  // Bounded: each pass consumes one buffer; corrupt ones are skipped until the deadline.
  for (uint32_t pass = 0; pass < 4 * kMaxBuffers + 4; ++pass) {
    v4l2_buffer b{};
    if (Status s = wait_and_dequeue(deadline, timeout_ms, just_reopened, b); !s.ok()) return s;
    const Status x = consume(b, out);
    if (x.code != Errc::corrupt) return x;
  }
  return Status{Errc::corrupt, 0};
}

}  // namespace lrnav::v4l2
