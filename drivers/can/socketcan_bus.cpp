// SPDX-License-Identifier: MIT
#include "drivers/can/socketcan_bus.h"

#include <linux/can.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

namespace lrnav::can {

SocketCanBus::SocketCanBus(const char* iface) { std::snprintf(iface_, sizeof iface_, "%s", iface); }

Status SocketCanBus::open() {
  close();
  os::UniqueFd fd(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (!fd.valid()) return Status(Errc::not_supported, errno);
  ifreq ifr{};
  std::snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", iface_);
  if (::ioctl(fd.get(), SIOCGIFINDEX, &ifr) < 0) return Status(Errc::no_device, errno);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) return Status(Errc::io, errno);
  fd_ = std::move(fd);
  return {};
}

void SocketCanBus::close() { fd_.reset(); }

Status SocketCanBus::send(const CanFrame& f) {
  if (!fd_.valid()) return Errc::bad_state;
  can_frame k{};
  k.can_id = f.id & CAN_SFF_MASK;
  k.can_dlc = f.len > 8 ? 8 : f.len;
  std::memcpy(k.data, f.data.data(), k.can_dlc);
  const ssize_t n = ::write(fd_.get(), &k, sizeof k);
  if (n == static_cast<ssize_t>(sizeof k)) return {};
  if (n < 0 && (errno == EAGAIN || errno == ENOBUFS)) return Status(Errc::busy, errno);
  return Status(errno == ENETDOWN || errno == ENODEV ? Errc::disconnected : Errc::io, errno);
}

Result<bool> SocketCanBus::receive(CanFrame& f) {
  if (!fd_.valid()) return Errc::bad_state;
  can_frame k{};
  const ssize_t n = ::read(fd_.get(), &k, sizeof k);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return false;
    return Result<bool>(errno == ENETDOWN || errno == ENODEV ? Errc::disconnected : Errc::io, errno);
  }
  if (n != static_cast<ssize_t>(sizeof k)) return Errc::corrupt;
  if (k.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) return false;  // not ours: skip
  f.id = k.can_id & CAN_SFF_MASK;
  f.len = k.can_dlc > 8 ? 8 : k.can_dlc;
  f.data = {};
  std::memcpy(f.data.data(), k.data, f.len);
  return true;
}

void SocketCanBus::wait(int timeout_ms) {
  if (!fd_.valid()) return;
  pollfd p{fd_.get(), POLLIN, 0};
  ::poll(&p, 1, timeout_ms);
}

}  // namespace lrnav::can
