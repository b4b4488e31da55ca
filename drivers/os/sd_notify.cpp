// SPDX-License-Identifier: MIT
#include "drivers/os/sd_notify.h"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace lrnav::os {

Status SdNotifier::open() {
  const char* sock = std::getenv("NOTIFY_SOCKET");
  if (!sock || !*sock) return {};
  const size_t n = std::strlen(sock);
  if ((sock[0] != '/' && sock[0] != '@') || n >= sizeof path_) return Errc::invalid_argument;
  std::memcpy(path_, sock, n);
  path_len_ = static_cast<int>(n);
  if (path_[0] == '@') path_[0] = '\0';  // abstract namespace
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return {Errc::io, errno};
  fd_.reset(fd);
  const char* wd = std::getenv("WATCHDOG_USEC");
  const char* wpid = std::getenv("WATCHDOG_PID");
  if (wd && (!wpid || std::strtol(wpid, nullptr, 10) == static_cast<long>(::getpid()))) {
    char* end = nullptr;
    const long long v = std::strtoll(wd, &end, 10);
    if (end && *end == '\0' && v > 0) watchdog_us_ = v;
  }
  return {};
}

Status SdNotifier::send(const char* message) {
  if (!fd_.valid()) return {};
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::memcpy(addr.sun_path, path_, static_cast<size_t>(path_len_));
  const socklen_t len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + static_cast<size_t>(path_len_));
  const ssize_t r = ::sendto(fd_.get(), message, std::strlen(message), MSG_NOSIGNAL | MSG_DONTWAIT,
                             reinterpret_cast<const sockaddr*>(&addr), len);
  if (r < 0) return {Errc::io, errno};
  return {};
}

Status SdNotifier::status(const char* text) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "STATUS=%s", text);
  return send(buf);
}

}  // namespace lrnav::os
