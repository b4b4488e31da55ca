// SPDX-License-Identifier: MIT
// The system-call layer under the camera driver: one method per V4L2 ioctl the driver uses,
// each returning a Status with errno and never logging (the caller knows the context and logs
// once). KernelV4l2Device talks to /dev/videoN; tests substitute a fake that scripts the
// kernel's answers, so the driver logic runs without a camera.
#pragma once

#include <linux/videodev2.h>

#include <cstddef>
#include <cstdint>

#include "core/status.h"

namespace lrnav::v4l2 {

// Capture buffers in the ring (VIDIOC_REQBUFS asks for a few; the kernel may grant fewer).
inline constexpr uint32_t kMaxBuffers = 8;

class V4l2Device {
 public:
  virtual ~V4l2Device() = default;

  // Opens the node read-write and non-blocking. ENOENT/ENODEV map to Errc::no_device.
  virtual Status open(const char* path) = 0;
  // Unmaps every buffer and closes the node; safe to call when closed.
  virtual void close() = 0;
  [[nodiscard]] virtual bool is_open() const = 0;

  virtual Status query_capability(v4l2_capability& cap) = 0;           // VIDIOC_QUERYCAP
  virtual Status enum_format(v4l2_fmtdesc& desc) = 0;                  // VIDIOC_ENUM_FMT
  virtual Status enum_frame_size(v4l2_frmsizeenum& size) = 0;          // VIDIOC_ENUM_FRAMESIZES
  virtual Status enum_frame_interval(v4l2_frmivalenum& ival) = 0;      // VIDIOC_ENUM_FRAMEINTERVALS
  virtual Status set_format(v4l2_format& fmt) = 0;                     // VIDIOC_S_FMT
  virtual Status get_stream_parm(v4l2_streamparm& parm) = 0;           // VIDIOC_G_PARM
  virtual Status set_stream_parm(v4l2_streamparm& parm) = 0;           // VIDIOC_S_PARM
  virtual Status request_buffers(v4l2_requestbuffers& req) = 0;        // VIDIOC_REQBUFS
  virtual Status query_buffer(v4l2_buffer& buf) = 0;                   // VIDIOC_QUERYBUF
  virtual Status queue_buffer(v4l2_buffer& buf) = 0;                   // VIDIOC_QBUF
  virtual Status dequeue_buffer(v4l2_buffer& buf) = 0;                 // VIDIOC_DQBUF (EAGAIN: none ready)
  virtual Status stream_on() = 0;                                      // VIDIOC_STREAMON
  virtual Status stream_off() = 0;                                     // VIDIOC_STREAMOFF

  // mmap()s buffer index (offset and length from VIDIOC_QUERYBUF); the device owns the mapping.
  virtual Status map_buffer(uint32_t index, uint32_t offset, uint32_t length) = 0;
  virtual void unmap_buffers() = 0;
  [[nodiscard]] virtual const uint8_t* buffer_data(uint32_t index) const = 0;
  [[nodiscard]] virtual size_t buffer_length(uint32_t index) const = 0;

  // poll() for a filled buffer. ok: readable; Errc::timeout: nothing within timeout_ms;
  // Errc::disconnected: POLLERR/POLLHUP without data (stream broken or device gone: the
  // caller finds out which from VIDIOC_DQBUF).
  virtual Status wait_readable(int32_t timeout_ms) = 0;
};

}  // namespace lrnav::v4l2
