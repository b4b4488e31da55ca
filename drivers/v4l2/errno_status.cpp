// SPDX-License-Identifier: MIT
#include "drivers/v4l2/errno_status.h"

#include <cerrno>
#include <cstring>

namespace lrnav::v4l2 {

Status status_from_errno(int err) {
  switch (err) {
    case 0: return Status{Errc::io, 0};
    case ENODEV:
    case ENXIO:
    case ENOENT: return Status{Errc::no_device, err};
    case ETIMEDOUT: return Status{Errc::timeout, err};
    case EAGAIN: return Status{Errc::busy, err};
    case EBUSY: return Status{Errc::busy, err};
    case EINVAL:
    case ENOTTY: return Status{Errc::not_supported, err};
    case ENOMEM:
    case ENOSPC: return Status{Errc::overflow, err};
    default: return Status{Errc::io, err};
  }
}

const char* status_text(Status s) {
  if (s.sys_errno != 0) return std::strerror(s.sys_errno);
  return errc_name(s.code);
}

}  // namespace lrnav::v4l2
