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
#include <utility>

namespace lrnav::p3at_sim {

namespace {
int64_t mono_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}
}  // namespace

SimServer::SimServer(const SimConfig& cfg) : ctl_(cfg) {}

SimServer::~SimServer() { stop(); }

Status SimServer::serve_pty() {
  if (running_) return Errc::bad_state;
  os::UniqueFd m(posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (!m.valid()) return Status(Errc::no_device, errno);
  if (grantpt(m.get()) != 0 || unlockpt(m.get()) != 0) return Status(Errc::io, errno);
  const char* name = ptsname(m.get());
  if (!name) return Errc::io;
  std::snprintf(slave_path_, sizeof slave_path_, "%s", name);
  // Raw mode on the slave side so that nothing is echoed or translated even before the
  // client configures it; keeping one slave descriptor open keeps the master from seeing
  // hang-ups while the client reopens the port.
  slave_keep_.reset(::open(slave_path_, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC));
  if (slave_keep_.valid()) {
    termios t{};
    if (tcgetattr(slave_keep_.get(), &t) == 0) {
      cfmakeraw(&t);
      tcsetattr(slave_keep_.get(), TCSANOW, &t);
    }
  }
  master_ = std::move(m);
  running_ = true;
  thread_ = std::thread([this] { run(); });
  return {};
}

Status SimServer::serve_tcp(const char* host, int port) {
  if (running_) return Errc::bad_state;
  os::UniqueFd l(::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0));
  if (!l.valid()) return Status(Errc::io, errno);
  const int one = 1;
  setsockopt(l.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  if (inet_pton(AF_INET, host, &a.sin_addr) != 1) return Errc::invalid_argument;
  if (::bind(l.get(), reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(l.get(), 1) != 0)
    return Status(Errc::io, errno);
  socklen_t len = sizeof a;
  getsockname(l.get(), reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  listen_ = std::move(l);
  running_ = true;
  thread_ = std::thread([this] { run(); });
  return {};
}

void SimServer::stop() {
  if (running_.exchange(false) && thread_.joinable()) thread_.join();
  client_.reset();
  connected_ = false;
  listen_.reset();
  slave_keep_.reset();
  master_.reset();
}

void SimServer::drop_client() {
  client_.reset();
  connected_ = false;
  std::lock_guard<std::mutex> lock(mu_);
  ctl_.reset_link();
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
    if (k == 0 && fd != master_.get()) {  // TCP client went away
      drop_client();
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
    const ssize_t k = fd == master_.get() ? ::write(fd, buf + done, n - done)
                                       : ::send(fd, buf + done, n - done, MSG_NOSIGNAL);
    if (k <= 0) break;  // full or gone: the bytes are lost, as on a real line
    done += static_cast<size_t>(k);
  }
}

void SimServer::run() {
  while (running_) {
    const int64_t now = mono_us();
    if (master_.valid()) {
      pollfd p{master_.get(), POLLIN, 0};
      ::poll(&p, 1, 5);
      pump(master_.get(), mono_us());
      continue;
    }
    if (kick_.exchange(false) && client_.valid()) drop_client();
    if (!client_.valid()) {
      pollfd p{listen_.get(), POLLIN, 0};
      if (::poll(&p, 1, 5) > 0) {
        os::UniqueFd c(::accept4(listen_.get(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC));
        if (c.valid()) {
          const int one = 1;
          setsockopt(c.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
          std::lock_guard<std::mutex> lock(mu_);
          ctl_.reset_link();
          client_ = std::move(c);
          connected_ = true;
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
    pollfd p{client_.get(), POLLIN, 0};
    ::poll(&p, 1, 5);
    pump(client_.get(), mono_us());
  }
}

}  // namespace lrnav::p3at_sim
