// SPDX-License-Identifier: MIT
#include "drivers/v4l2/kernel_v4l2_device.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <time.h>

#include <cerrno>

#include "drivers/v4l2/errno_status.h"

namespace lrnav::v4l2 {

Status KernelV4l2Device::open(const char* path) {
  close();
  int fd;
  do {
    fd = ::open(path, O_RDWR | O_NONBLOCK | O_CLOEXEC);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) return status_from_errno(errno);
  fd_.reset(fd);
  return {};
}

void KernelV4l2Device::close() {
  unmap_buffers();  // mappings first: they hold a reference on the device's buffers
  fd_.reset();
}

Status KernelV4l2Device::xioctl(unsigned long request, void* arg) {
  if (!fd_.valid()) return Status{Errc::bad_state, EBADF};
  int rc;
  do {
    rc = ::ioctl(fd_.get(), request, arg);
  } while (rc < 0 && errno == EINTR);
  if (rc < 0) return status_from_errno(errno);
  return {};
}

Status KernelV4l2Device::query_capability(v4l2_capability& cap) { return xioctl(VIDIOC_QUERYCAP, &cap); }
Status KernelV4l2Device::enum_format(v4l2_fmtdesc& desc) { return xioctl(VIDIOC_ENUM_FMT, &desc); }
Status KernelV4l2Device::enum_frame_size(v4l2_frmsizeenum& size) { return xioctl(VIDIOC_ENUM_FRAMESIZES, &size); }
Status KernelV4l2Device::enum_frame_interval(v4l2_frmivalenum& ival) {
  return xioctl(VIDIOC_ENUM_FRAMEINTERVALS, &ival);
}
Status KernelV4l2Device::set_format(v4l2_format& fmt) { return xioctl(VIDIOC_S_FMT, &fmt); }
Status KernelV4l2Device::get_stream_parm(v4l2_streamparm& parm) { return xioctl(VIDIOC_G_PARM, &parm); }
Status KernelV4l2Device::set_stream_parm(v4l2_streamparm& parm) { return xioctl(VIDIOC_S_PARM, &parm); }
Status KernelV4l2Device::request_buffers(v4l2_requestbuffers& req) { return xioctl(VIDIOC_REQBUFS, &req); }
Status KernelV4l2Device::query_buffer(v4l2_buffer& buf) { return xioctl(VIDIOC_QUERYBUF, &buf); }
Status KernelV4l2Device::queue_buffer(v4l2_buffer& buf) { return xioctl(VIDIOC_QBUF, &buf); }
Status KernelV4l2Device::dequeue_buffer(v4l2_buffer& buf) { return xioctl(VIDIOC_DQBUF, &buf); }
Status KernelV4l2Device::stream_on() {
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  return xioctl(VIDIOC_STREAMON, &type);
}
Status KernelV4l2Device::stream_off() {
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  return xioctl(VIDIOC_STREAMOFF, &type);
}

Status KernelV4l2Device::map_buffer(uint32_t index, uint32_t offset, uint32_t length) {
  if (index >= kMaxBuffers) return Status{Errc::overflow, 0};
  if (!fd_.valid()) return Status{Errc::bad_state, EBADF};
  return maps_[index].map(fd_.get(), length, offset);
}

void KernelV4l2Device::unmap_buffers() {
  for (MemoryMapping& m : maps_) m.reset();
}

const uint8_t* KernelV4l2Device::buffer_data(uint32_t index) const {
  return index < kMaxBuffers ? maps_[index].data() : nullptr;
}

size_t KernelV4l2Device::buffer_length(uint32_t index) const {
  return index < kMaxBuffers ? maps_[index].length() : 0;
}

namespace {
int64_t monotonic_ms() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000 + ts.tv_nsec / 1000000;
}
}  // namespace

Status KernelV4l2Device::wait_readable(int32_t timeout_ms) {
  if (!fd_.valid()) return Status{Errc::bad_state, EBADF};
  const int64_t deadline = monotonic_ms() + timeout_ms;
  for (;;) {
    pollfd p{fd_.get(), POLLIN, 0};
    const int64_t left = deadline - monotonic_ms();
    const int rc = ::poll(&p, 1, left > 0 ? static_cast<int>(left) : 0);
    if (rc < 0) {
      if (errno == EINTR) continue;
      return status_from_errno(errno);
    }
    if (rc == 0) return Status{Errc::timeout, 0};
    if (p.revents & POLLIN) return {};
    if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) return Status{Errc::disconnected, 0};
    if (left <= 0) return Status{Errc::timeout, 0};
  }
}

}  // namespace lrnav::v4l2
