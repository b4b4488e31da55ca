// SPDX-License-Identifier: MIT
// V4l2Device over a real /dev/videoN: ioctl() retried on EINTR, poll(), mmap().
#pragma once

#include <array>

#include "drivers/v4l2/memory_mapping.h"
#include "drivers/os/unique_fd.h"
#include "drivers/v4l2/v4l2_device.h"

namespace lrnav::v4l2 {

class KernelV4l2Device final : public V4l2Device {
 public:
  KernelV4l2Device() = default;
  ~KernelV4l2Device() override { close(); }

  Status open(const char* path) override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return fd_.valid(); }

  Status query_capability(v4l2_capability& cap) override;
  Status enum_format(v4l2_fmtdesc& desc) override;
  Status enum_frame_size(v4l2_frmsizeenum& size) override;
  Status enum_frame_interval(v4l2_frmivalenum& ival) override;
  Status set_format(v4l2_format& fmt) override;
  Status get_stream_parm(v4l2_streamparm& parm) override;
  Status set_stream_parm(v4l2_streamparm& parm) override;
  Status request_buffers(v4l2_requestbuffers& req) override;
  Status query_buffer(v4l2_buffer& buf) override;
  Status queue_buffer(v4l2_buffer& buf) override;
  Status dequeue_buffer(v4l2_buffer& buf) override;
  Status stream_on() override;
  Status stream_off() override;

  Status map_buffer(uint32_t index, uint32_t offset, uint32_t length) override;
  void unmap_buffers() override;
  [[nodiscard]] const uint8_t* buffer_data(uint32_t index) const override;
  [[nodiscard]] size_t buffer_length(uint32_t index) const override;

  Status wait_readable(int32_t timeout_ms) override;

 private:
  Status xioctl(unsigned long request, void* arg);
  os::UniqueFd fd_;
  std::array<MemoryMapping, kMaxBuffers> maps_{};
};

}  // namespace lrnav::v4l2
