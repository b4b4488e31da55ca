// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <string>

#include "drivers/os/sd_notify.h"

namespace lrnav::os {
namespace {

// A receiving socket standing in for systemd's notification socket.
class NotifySocket {
 public:
  explicit NotifySocket(bool abstract) {
    fd_.reset(::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0));
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    name_ = (abstract ? "@lrnav-test-" : "/tmp/lrnav-notify-") + std::to_string(::getpid());
    std::memcpy(a.sun_path, name_.data(), name_.size());
    if (abstract) a.sun_path[0] = '\0';
    else ::unlink(name_.c_str());
    const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + name_.size());
    ok_ = ::bind(fd_.get(), reinterpret_cast<sockaddr*>(&a), len) == 0;
    abstract_ = abstract;
  }
  ~NotifySocket() { if (!abstract_) ::unlink(name_.c_str()); }
  bool ok() const { return ok_; }
  const std::string& name() const { return name_; }
  std::string receive() {
    char buf[512];
    const ssize_t n = ::recv(fd_.get(), buf, sizeof buf, MSG_DONTWAIT);
    return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
  }

 private:
  UniqueFd fd_;
  std::string name_;
  bool ok_ = false, abstract_ = false;
};

TEST(SdNotify, NoSocketIsANoOp) {
  ::unsetenv("NOTIFY_SOCKET");
  SdNotifier n;
  ASSERT_TRUE(n.open().ok());
  EXPECT_FALSE(n.enabled());
  EXPECT_TRUE(n.ready().ok());
}

TEST(SdNotify, SendsReadyWatchdogStatusStoppingToPathSocket) {
  NotifySocket s(false);
  ASSERT_TRUE(s.ok());
  ::setenv("NOTIFY_SOCKET", s.name().c_str(), 1);
  ::setenv("WATCHDOG_USEC", "2000000", 1);
  ::unsetenv("WATCHDOG_PID");
  SdNotifier n;
  ASSERT_TRUE(n.open().ok());
  EXPECT_TRUE(n.enabled());
  EXPECT_EQ(n.watchdog_interval_us(), 1000000);
  ASSERT_TRUE(n.ready().ok());
  EXPECT_EQ(s.receive(), "READY=1");
  ASSERT_TRUE(n.watchdog().ok());
  EXPECT_EQ(s.receive(), "WATCHDOG=1");
  ASSERT_TRUE(n.status("exploring").ok());
  EXPECT_EQ(s.receive(), "STATUS=exploring");
  ASSERT_TRUE(n.stopping().ok());
  EXPECT_EQ(s.receive(), "STOPPING=1");
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
}

TEST(SdNotify, AbstractNamespaceSocket) {
  NotifySocket s(true);
  ASSERT_TRUE(s.ok());
  ::setenv("NOTIFY_SOCKET", s.name().c_str(), 1);
  SdNotifier n;
  ASSERT_TRUE(n.open().ok());
  ASSERT_TRUE(n.ready().ok());
  EXPECT_EQ(s.receive(), "READY=1");
  ::unsetenv("NOTIFY_SOCKET");
}

TEST(SdNotify, WatchdogForAnotherPidIsIgnoredAndBadSocketRejected) {
  ::setenv("NOTIFY_SOCKET", "/tmp/x", 1);
  ::setenv("WATCHDOG_USEC", "2000000", 1);
  ::setenv("WATCHDOG_PID", "1", 1);
  SdNotifier n;
  ASSERT_TRUE(n.open().ok());
  EXPECT_EQ(n.watchdog_interval_us(), 0);
  ::setenv("NOTIFY_SOCKET", "relative/path", 1);
  SdNotifier bad;
  EXPECT_EQ(bad.open().code, Errc::invalid_argument);
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
}

}  // namespace
}  // namespace lrnav::os
