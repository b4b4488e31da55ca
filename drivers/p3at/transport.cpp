// SPDX-License-Identifier: MIT
#include "drivers/p3at/transport.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace lrnav::p3at {

int64_t monotonic_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

Result<size_t> Transport::read(uint8_t* buf, size_t n, int timeout_ms) {
  if (!fd_.valid()) return Errc::bad_state;
  pollfd p{fd_.get(), POLLIN, 0};
  const int r = ::poll(&p, 1, timeout_ms);
  if (r < 0) return errno == EINTR ? Result<size_t>(size_t{0}) : Result<size_t>(Errc::io, errno);
  if (r == 0) return size_t{0};
  if (p.revents & POLLNVAL) return Errc::io;
  const ssize_t k = ::read(fd_.get(), buf, n);
  if (k > 0) return static_cast<size_t>(k);
  if (k == 0) return Errc::disconnected;  // peer closed (socket) or hang-up (pty)
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return size_t{0};
  if (errno == EIO) return Errc::disconnected;  // pty master closed
  return Result<size_t>(Errc::io, errno);
}

bool Transport::wait_readable(int timeout_ms) {
  if (!fd_.valid()) return false;
  pollfd p{fd_.get(), POLLIN, 0};
  return ::poll(&p, 1, timeout_ms) > 0;
}

ssize_t Transport::write_some(const uint8_t* buf, size_t n) { return ::write(fd_.get(), buf, n); }

Status Transport::write(const uint8_t* buf, size_t n, int timeout_ms) {
  if (!fd_.valid()) return Errc::bad_state;
  const int64_t deadline = monotonic_us() + int64_t{timeout_ms} * 1000;
  size_t done = 0;
  while (done < n) {
    const ssize_t k = write_some(buf + done, n - done);
    if (k > 0) {
      done += static_cast<size_t>(k);
      continue;
    }
    if (k < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
      return Status(errno == EPIPE || errno == ECONNRESET || errno == EIO ? Errc::disconnected : Errc::io, errno);
    const int64_t left_us = deadline - monotonic_us();
    if (left_us <= 0) return Errc::timeout;
    pollfd p{fd_.get(), POLLOUT, 0};
    ::poll(&p, 1, static_cast<int>(left_us / 1000) + 1);
  }
  return {};
}

namespace {
speed_t to_speed(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    default: return B0;
  }
}
}  // namespace

SerialTransport::SerialTransport(const char* device, int baud) : baud_(baud) {
  std::snprintf(device_, sizeof device_, "%s", device);
}

Status SerialTransport::open() {
  close();
  if (to_speed(baud_) == B0) return Errc::invalid_argument;
  os::UniqueFd fd(::open(device_, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (!fd.valid()) return Status(errno == ENOENT ? Errc::no_device : Errc::io, errno);
  termios t{};
  if (tcgetattr(fd.get(), &t) != 0) return Status(Errc::io, errno);
  cfmakeraw(&t);  // raw: no echo, no line editing, no translation
  t.c_cflag &= static_cast<tcflag_t>(~(PARENB | CSTOPB | CSIZE | CRTSCTS));
  t.c_cflag |= CS8 | CLOCAL | CREAD;  // 8N1, ignore modem lines
  t.c_iflag &= static_cast<tcflag_t>(~(IXON | IXOFF | IXANY));
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, to_speed(baud_));
  cfsetospeed(&t, to_speed(baud_));
  if (tcsetattr(fd.get(), TCSANOW, &t) != 0) return Status(Errc::io, errno);
  tcflush(fd.get(), TCIOFLUSH);
  fd_ = std::move(fd);
  return {};
}

Status SerialTransport::set_baud(int baud) {
  if (to_speed(baud) == B0) return Errc::invalid_argument;
  if (!fd_.valid()) {
    baud_ = baud;
    return {};
  }
  tcdrain(fd_.get());
  termios t{};
  if (tcgetattr(fd_.get(), &t) != 0) return Status(Errc::io, errno);
  cfsetispeed(&t, to_speed(baud));
  cfsetospeed(&t, to_speed(baud));
  if (tcsetattr(fd_.get(), TCSANOW, &t) != 0) return Status(Errc::io, errno);
  baud_ = baud;
  return {};
}

TcpTransport::TcpTransport(const char* host, int port, int connect_timeout_ms)
    : port_(port), connect_timeout_ms_(connect_timeout_ms) {
  std::snprintf(host_, sizeof host_, "%s", host);
  std::snprintf(desc_, sizeof desc_, "%s:%d", host, port);
}

ssize_t TcpTransport::write_some(const uint8_t* buf, size_t n) {
  return ::send(fd_.get(), buf, n, MSG_NOSIGNAL);
}

Status TcpTransport::open() {
  close();
  if (!resolved_) {
    addrinfo hints{};
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    char port[16];
    std::snprintf(port, sizeof port, "%d", port_);
    addrinfo* res = nullptr;
    if (getaddrinfo(host_, port, &hints, &res) != 0 || !res) return Errc::no_device;
    std::memcpy(&addr_, res->ai_addr, res->ai_addrlen);
    addr_len_ = res->ai_addrlen;
    freeaddrinfo(res);
    resolved_ = true;
  }
  os::UniqueFd fd(::socket(addr_.ss_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!fd.valid()) return Status(Errc::io, errno);
  if (::connect(fd.get(), reinterpret_cast<const sockaddr*>(&addr_), addr_len_) != 0) {
    if (errno != EINPROGRESS) return Status(Errc::no_device, errno);
    pollfd p{fd.get(), POLLOUT, 0};
    if (::poll(&p, 1, connect_timeout_ms_) <= 0) return Errc::timeout;
    int err = 0;
    socklen_t len = sizeof err;
    getsockopt(fd.get(), SOL_SOCKET, SO_ERROR, &err, &len);
    if (err != 0) return Status(Errc::no_device, err);
  }
  const int one = 1;
  setsockopt(fd.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  fd_ = std::move(fd);
  return {};
}

}  // namespace lrnav::p3at
