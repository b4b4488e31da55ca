// SPDX-License-Identifier: MIT
// A move-only owner of an mmap()ed region (a V4L2 streaming buffer): unmapped exactly once.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/status.h"

namespace lrnav::v4l2 {

class MemoryMapping {
 public:
  MemoryMapping() = default;
  ~MemoryMapping() { reset(); }
  MemoryMapping(const MemoryMapping&) = delete;
  MemoryMapping& operator=(const MemoryMapping&) = delete;
  MemoryMapping(MemoryMapping&& o) noexcept : data_(o.data_), length_(o.length_) {
    o.data_ = nullptr;
    o.length_ = 0;
  }
  MemoryMapping& operator=(MemoryMapping&& o) noexcept;

  // Maps length bytes of fd at offset, read-only and shared (what V4L2 capture buffers need).
  // On failure the mapping stays empty and the status carries errno.
  Status map(int fd, size_t length, int64_t offset);
  void reset();

  [[nodiscard]] const uint8_t* data() const { return data_; }
  [[nodiscard]] size_t length() const { return length_; }
  [[nodiscard]] bool mapped() const { return data_ != nullptr; }

 private:
  const uint8_t* data_ = nullptr;
  size_t length_ = 0;
};

}  // namespace lrnav::v4l2
