// SPDX-License-Identifier: MIT
#include "drivers/v4l2/memory_mapping.h"

#include <sys/mman.h>

#include <cerrno>

#include "drivers/v4l2/errno_status.h"

namespace lrnav::v4l2 {

MemoryMapping& MemoryMapping::operator=(MemoryMapping&& o) noexcept {
  if (this != &o) {
    reset();
    data_ = o.data_;
    length_ = o.length_;
    o.data_ = nullptr;
    o.length_ = 0;
  }
  return *this;
}

Status MemoryMapping::map(int fd, size_t length, int64_t offset) {
  reset();
  void* p = ::mmap(nullptr, length, PROT_READ, MAP_SHARED, fd, static_cast<off_t>(offset));
  if (p == MAP_FAILED) return status_from_errno(errno);
  data_ = static_cast<const uint8_t*>(p);
  length_ = length;
  return {};
}

void MemoryMapping::reset() {
  if (data_ != nullptr) ::munmap(const_cast<uint8_t*>(data_), length_);
  data_ = nullptr;
  length_ = 0;
}

}  // namespace lrnav::v4l2
