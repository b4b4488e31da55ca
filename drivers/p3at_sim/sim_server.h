// SPDX-License-Identifier: MIT
// Serves a SimController over a pseudo-terminal pair (posix_openpt: clients open
// slave_path() as a serial port) or a loopback TCP socket (one client at a time; a new
// client starts a new connection). A background thread moves bytes every few ms and steps
// the controller on CLOCK_MONOTONIC; with() runs code under the controller's lock.
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>

#include "core/status.h"
#include "drivers/os/unique_fd.h"
#include "drivers/p3at_sim/sim_controller.h"

namespace lrnav::p3at_sim {

class SimServer {
 public:
  explicit SimServer(const SimConfig& cfg = {});
  ~SimServer();
  SimServer(const SimServer&) = delete;
  SimServer& operator=(const SimServer&) = delete;

  // Creates the pty pair and starts serving; the client opens slave_path().
  Status serve_pty();
  // Listens on host:port (port 0 = any free port, see port()) and starts serving.
  Status serve_tcp(const char* host, int port);
  void stop();

  const char* slave_path() const { return slave_path_; }
  int port() const { return port_; }
  bool client_connected() const { return connected_.load(); }
  uint32_t clients_accepted() const { return accepted_.load(); }
  // Drops the current TCP client (the driver sees the peer close).
  void kick_client() { kick_.store(true); }

  template <class F>
  auto with(F&& f) {
    std::lock_guard<std::mutex> lock(mu_);
    return f(ctl_);
  }

 private:
  void run();
  void pump(int fd, int64_t now);

  SimController ctl_;
  std::mutex mu_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<bool> kick_{false};
  std::atomic<uint32_t> accepted_{0};
  void drop_client();

  os::UniqueFd master_;      // pty master
  os::UniqueFd slave_keep_;  // keeps the slave side configured while no client has it open
  os::UniqueFd listen_;
  os::UniqueFd client_;      // the TCP client; touched by the server thread only
  std::atomic<bool> connected_{false};
  char slave_path_[64] = {};
  int port_ = 0;
};

}  // namespace lrnav::p3at_sim
