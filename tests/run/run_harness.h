// SPDX-License-Identifier: MIT
// Test harness for `lrnav run`: a child process with its own environment and stderr file, a
// receiving notification socket (systemd's side of sd_notify), and a TCP tap between lrnav
// and the simulated controller that decodes and timestamps every client command.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "drivers/os/unique_fd.h"

namespace lrnav::test {

int64_t mono_us();

// A folder under /tmp, removed with its files.
class TempDir {
 public:
  explicit TempDir(const char* tag);
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// A datagram socket standing in for systemd's $NOTIFY_SOCKET.
class NotifySocket {
 public:
  explicit NotifySocket(const std::string& path);
  ~NotifySocket();
  bool ok() const { return fd_.valid(); }
  const std::string& path() const { return path_; }
  // Moves whatever arrived into messages(); returns how many.
  size_t drain();
  struct Message {
    int64_t t_us;
    std::string text;
  };
  const std::vector<Message>& messages() const { return msgs_; }
  size_t count_prefix(const std::string& prefix) const;

 private:
  os::UniqueFd fd_;
  std::string path_;
  std::vector<Message> msgs_;
};

// A client command as the simulated controller receives it.
struct WireCommand {
  int64_t t_us = 0;
  uint8_t cmd = 0;
  bool has_int = false;
  int value = 0;
};

// Listens on 127.0.0.1:<port()>, forwards each client to 127.0.0.1:upstream_port and back,
// and logs the client's commands.
class CommandTap {
 public:
  explicit CommandTap(int upstream_port);
  ~CommandTap();
  bool ok() const { return port_ > 0; }
  int port() const { return port_; }
  uint32_t clients() const { return clients_.load(); }
  std::vector<WireCommand> commands() const;

 private:
  void run();
  int upstream_;
  int port_ = 0;
  os::UniqueFd listen_;
  std::atomic<bool> running_{true};
  std::atomic<uint32_t> clients_{0};
  mutable std::mutex mu_;
  std::vector<WireCommand> log_;
  std::thread thread_;
};

// `lrnav ARGS` started with fork/exec (LRNAV_LRNAV_CMD), stderr into a file.
class Child {
 public:
  Child(const std::string& args, const std::vector<std::string>& env, const std::string& stderr_file);
  ~Child();  // SIGKILL if still running
  pid_t pid() const { return pid_; }
  bool running();
  // Waits up to timeout_ms; the exit status, or -1 (still running / killed by a signal).
  int wait(int timeout_ms);
  void signal(int sig);
  bool exited() const { return done_; }

 private:
  pid_t pid_ = -1;
  bool done_ = false;
  int status_ = -1;
};

std::string read_file(const std::string& path);
// A field of /proc/PID/status in kB ("VmRSS"), -1 if absent.
long proc_status_kb(pid_t pid, const char* field);
// The n largest resident mappings of /proc/PID/smaps, "rss_kB name" per line (by file).
std::string largest_mappings(pid_t pid, int n);

}  // namespace lrnav::test
