// SPDX-License-Identifier: MIT
#include "run_harness.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "drivers/p3at/protocol.h"

namespace lrnav::test {

int64_t mono_us() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
}

TempDir::TempDir(const char* tag) {
  std::string tmpl = std::string("/tmp/lrnav-") + tag + "-XXXXXX";
  std::vector<char> b(tmpl.begin(), tmpl.end());
  b.push_back('\0');
  const char* p = ::mkdtemp(b.data());
  path_ = p ? p : "/tmp";
}
TempDir::~TempDir() {
  std::error_code ec;
  if (path_ != "/tmp") std::filesystem::remove_all(path_, ec);
}

NotifySocket::NotifySocket(const std::string& path) : path_(path) {
  os::UniqueFd fd(::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0));
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (!fd.valid() || path.size() >= sizeof a.sun_path) return;
  std::memcpy(a.sun_path, path.data(), path.size());
  ::unlink(path.c_str());
  if (::bind(fd.get(), reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) return;
  fd_ = std::move(fd);
}
NotifySocket::~NotifySocket() {
  if (fd_.valid()) ::unlink(path_.c_str());
}
size_t NotifySocket::drain() {
  size_t n = 0;
  char buf[1024];
  for (;;) {
    const ssize_t got = ::recv(fd_.get(), buf, sizeof buf, MSG_DONTWAIT);
    if (got <= 0) break;
    msgs_.push_back({mono_us(), std::string(buf, static_cast<size_t>(got))});
    ++n;
  }
  return n;
}
size_t NotifySocket::count_prefix(const std::string& prefix) const {
  size_t n = 0;
  for (const Message& m : msgs_) n += m.text.compare(0, prefix.size(), prefix) == 0 ? 1 : 0;
  return n;
}

CommandTap::CommandTap(int upstream_port) : upstream_(upstream_port) {
  listen_.reset(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!listen_.valid()) return;
  const int one = 1;
  ::setsockopt(listen_.get(), SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  if (::bind(listen_.get(), reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listen_.get(), 4) != 0) return;
  socklen_t len = sizeof a;
  ::getsockname(listen_.get(), reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  thread_ = std::thread([this] { run(); });
}

CommandTap::~CommandTap() {
  running_.store(false);
  if (thread_.joinable()) thread_.join();
}

std::vector<WireCommand> CommandTap::commands() const {
  std::lock_guard<std::mutex> lock(mu_);
  return log_;
}

void CommandTap::run() {
  os::UniqueFd client, up;
  p3at::PacketParser parser;
  uint8_t buf[4096];
  while (running_.load()) {
    pollfd p[3] = {{listen_.get(), POLLIN, 0}, {client.get(), POLLIN, 0}, {up.get(), POLLIN, 0}};
    const nfds_t n = client.valid() ? 3 : 1;
    if (::poll(p, n, 5) <= 0) continue;
    if (p[0].revents & POLLIN) {
      os::UniqueFd c(::accept4(listen_.get(), nullptr, nullptr, SOCK_CLOEXEC));
      if (!c.valid()) continue;
      os::UniqueFd u(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0));
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      a.sin_port = htons(static_cast<uint16_t>(upstream_));
      if (::connect(u.get(), reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) continue;
      const int one = 1;
      ::setsockopt(u.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      ::setsockopt(c.get(), IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
      client = std::move(c);  // a new client replaces the old one, as on the simulator
      up = std::move(u);
      parser.reset();
      clients_.fetch_add(1);
      continue;
    }
    if (n == 3 && (p[1].revents & (POLLIN | POLLHUP | POLLERR))) {
      const ssize_t got = ::recv(client.get(), buf, sizeof buf, 0);
      if (got <= 0) {
        client.reset();
        up.reset();
        continue;
      }
      const int64_t t = mono_us();
      parser.push(buf, static_cast<size_t>(got));
      while (parser.next() == p3at::PacketParser::Result::packet) {
        p3at::DecodedCommand d;
        if (!p3at::decode_command(parser.payload(), parser.payload_size(), d)) continue;
        std::lock_guard<std::mutex> lock(mu_);
        log_.push_back({t, d.cmd, d.has_int, d.value});
      }
      (void)::send(up.get(), buf, static_cast<size_t>(got), MSG_NOSIGNAL);
    }
    if (n == 3 && up.valid() && (p[2].revents & (POLLIN | POLLHUP | POLLERR))) {
      const ssize_t got = ::recv(up.get(), buf, sizeof buf, 0);
      if (got <= 0) {
        client.reset();
        up.reset();
        continue;
      }
      (void)::send(client.get(), buf, static_cast<size_t>(got), MSG_NOSIGNAL);
    }
  }
}

Child::Child(const std::string& args, const std::vector<std::string>& env, const std::string& stderr_file) {
  std::vector<std::string> words;
  std::istringstream in(std::string(LRNAV_LRNAV_CMD) + " " + args);
  for (std::string w; in >> w;) words.push_back(w);
  pid_ = ::fork();
  if (pid_ == 0) {
    for (const std::string& e : env) ::putenv(const_cast<char*>(e.c_str()));
    const int fd = ::open(stderr_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) ::dup2(fd, 2);
    const int nul = ::open("/dev/null", O_RDWR);
    if (nul >= 0) {
      ::dup2(nul, 0);
      ::dup2(nul, 1);
    }
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    ::execvp(argv[0], argv.data());
    ::_exit(127);
  }
}

Child::~Child() {
  if (pid_ > 0 && !done_) {
    ::kill(pid_, SIGKILL);
    int st = 0;
    ::waitpid(pid_, &st, 0);
  }
}

bool Child::running() {
  if (done_ || pid_ <= 0) return false;
  int st = 0;
  if (::waitpid(pid_, &st, WNOHANG) == pid_) {
    done_ = true;
    status_ = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return false;
  }
  return true;
}

int Child::wait(int timeout_ms) {
  const int64_t end = mono_us() + int64_t{timeout_ms} * 1000;
  while (running() && mono_us() < end) ::usleep(2000);
  return done_ ? status_ : -1;
}

void Child::signal(int sig) {
  if (pid_ > 0 && !done_) ::kill(pid_, sig);
}

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

long proc_status_kb(pid_t pid, const char* field) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  const std::string key = std::string(field) + ":";
  for (std::string line; std::getline(f, line);)
    if (line.compare(0, key.size(), key) == 0) return std::strtol(line.c_str() + key.size(), nullptr, 10);
  return -1;
}

std::string largest_mappings(pid_t pid, int n) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/smaps");
  std::map<std::string, long> by_name;
  std::string name;
  for (std::string line; std::getline(f, line);) {
    if (!line.empty() && std::isxdigit(static_cast<unsigned char>(line[0])) && line.find('-') < 17) {
      // "addr-addr perms offset dev inode [path]"
      std::istringstream ls(line);
      std::string a, p, o, d, i;
      ls >> a >> p >> o >> d >> i;
      std::getline(ls, name);
      const auto b = name.find_first_not_of(' ');
      name = b == std::string::npos ? "[anon]" : name.substr(b);
    } else if (line.compare(0, 4, "Rss:") == 0) {
      by_name[name] += std::strtol(line.c_str() + 4, nullptr, 10);
    }
  }
  std::vector<std::pair<long, std::string>> v;
  for (const auto& [k, kb] : by_name) v.push_back({kb, k});
  std::sort(v.rbegin(), v.rend());
  std::string out;
  for (int k = 0; k < n && k < static_cast<int>(v.size()); ++k)
    out += std::to_string(v[static_cast<size_t>(k)].first) + " kB " + v[static_cast<size_t>(k)].second + "\n";
  return out;
}

}  // namespace lrnav::test
