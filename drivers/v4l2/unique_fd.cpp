// SPDX-License-Identifier: MIT
#include "drivers/v4l2/unique_fd.h"

#include <unistd.h>

namespace lrnav::v4l2 {

void UniqueFd::reset(int fd) {
  // close() is not retried on EINTR: on Linux the descriptor is released either way.
  if (fd_ >= 0) ::close(fd_);
  fd_ = fd;
}

}  // namespace lrnav::v4l2
