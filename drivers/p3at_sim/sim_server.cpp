// SPDX-License-Identifier: MIT
#include "drivers/p3at_sim/sim_server.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace lrnav::p3at_sim {

namespace {
int64_t mono_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}
void close_fd(int& fd) {
  if (fd >= 0) ::close(fd);
  fd = -1;
}
}  // namespace

SimServer::SimServer(const SimConfig& cfg) : ctl_(cfg) {}

SimServer::~SimServer() { stop(); }

Status SimServer::serve_pty() {
  if (running_) return Errc::bad_state;
  master_fd_ = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (master_fd_ < 0) return Status(Errc::no_device, errno);
  if (grantpt(master_fd_) != 0 || unlockpt(master_fd_) != 0) {
    const int e = errno;
    close_fd(master_fd_);
    return Status(Errc::io, e);
  }
  const char* name = ptsname(master_fd_);
  if (!name) {
    close_fd(master_fd_);
    return Errc::io;
  }
  std::snprintf(slave_path_, sizeof slave_path_, "%s", name);
  // Raw mode on the slave side so that nothing is echoed or translated even before the
  // client configures it; keeping one slave descriptor open keeps the master from seeing
  // hang-ups while the client reopens the port.
  slave_keep_fd_ = ::open(slave_path_, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (slave_keep_fd_ >= 0) {
    termios t{};
    if (tcgetattr(slave_keep_fd_, &t) == 0) {
      cfmakeraw(&t);
      tcsetattr(slave_keep_fd_, TCSANOW, &t);
    }
  }
  running_ = true;
  thread_ = std::thread([this] { run(); });
  return {};
}

Status SimServer::serve_tcp(const char* host, int port) {
  if (running_) return Errc::bad_state;
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) return Status(Errc::io, errno);
  const int one = 1;
  setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  if (inet_pton(AF_INET, host, &a.sin_addr) != 1) {
    close_fd(listen_fd_);
    return Errc::invalid_argument;
  }
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listen_fd_, 1) != 0) {
    const int e = errno;
    close_fd(listen_fd_);
    return Status(Errc::io, e);
  }
  socklen_t len = sizeof a;
  getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  running_ = true;
  thread_ = std::thread([this] { run(); });
  return {};
}

void SimServer::stop() {
  if (running_.exchange(false) && thread_.joinable()) thread_.join();
  int c = client_fd_.exchange(-1);
  close_fd(c);
  close_fd(listen_fd_);
  close_fd(slave_keep_fd_);
  close_fd(master_fd_);
}

void SimServer::pump(int fd, int64_t now) {
  uint8_t buf[512];
  for (int i = 0; i < 8; ++i) {
    const ssize_t k = ::read(fd, buf, sizeof buf);
    if (k > 0) {
      std::lock_guard<std::mutex> lock(mu_);
      ctl_.receive(buf, static_cast<size_t>(k), now);
      continue;
    }
    if (k == 0 && fd != master_fd_) {  // TCP client went away
      int c = client_fd_.exchange(-1);
      close_fd(c);
      std::lock_guard<std::mutex> lock(mu_);
      ctl_.reset_link();
      return;
    }
    break;  // EAGAIN, or EIO on a pty without a client
  }
  size_t n;
  {
    std::lock_guard<std::mutex> lock(mu_);
    ctl_.step(now);
    n = ctl_.take_output(buf, sizeof buf);
  }
  size_t done = 0;
  while (done < n) {
    const ssize_t k = fd == master_fd_ ? ::write(fd, buf + done, n - done)
                                       : ::send(fd, buf + done, n - done, MSG_NOSIGNAL);
    if (k <= 0) break;  // full or gone: the bytes are lost, as on a real line
    done += static_cast<size_t>(k);
  }
}

void SimServer::run() {
  while (running_) {
    const int64_t now = mono_us();
    if (master_fd_ >= 0) {
      pollfd p{master_fd_, POLLIN, 0};
      ::poll(&p, 1, 5);
      pump(master_fd_, mono_us());
      continue;
    }
    if (kick_.exchange(false)) {
      int c = client_fd_.exchange(-1);
      close_fd(c);
      std::lock_guard<std::mutex> lock(mu_);
      ctl_.reset_link();
    }
    if (client_fd_ < 0) {
      pollfd p{listen_fd_, POLLIN, 0};
      if (::poll(&p, 1, 5) > 0) {
        const int c = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (c >= 0) {
          const int one = 1;
          setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
          std::lock_guard<std::mutex> lock(mu_);
          ctl_.reset_link();
          client_fd_ = c;
          ++accepted_;
        }
      }
      std::lock_guard<std::mutex> lock(mu_);
      ctl_.step(now);  // the robot keeps moving (and its watchdog keeps running)
      uint8_t sink[256];
      while (ctl_.take_output(sink, sizeof sink) > 0) {
      }
      continue;
    }
    pollfd p{client_fd_, POLLIN, 0};
    ::poll(&p, 1, 5);
    pump(client_fd_, mono_us());
  }
}

}  // namespace lrnav::p3at_sim
