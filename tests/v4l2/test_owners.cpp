// SPDX-License-Identifier: MIT
// The move-only owners and the kernel syscall layer on descriptors that are not cameras.
#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "drivers/v4l2/errno_status.h"
#include "drivers/v4l2/kernel_v4l2_device.h"
#include "drivers/v4l2/memory_mapping.h"

namespace lrnav::v4l2 {
namespace {

TEST(MemoryMapping, MapsMovesAndUnmapsOnce) {
  const int fd = memfd_create("lrnav-test", MFD_CLOEXEC);
  ASSERT_GE(fd, 0);
  os::UniqueFd owner(fd);
  const char text[] = "frame bytes";
  ASSERT_EQ(ftruncate(fd, 4096), 0);
  ASSERT_EQ(pwrite(fd, text, sizeof text, 0), static_cast<ssize_t>(sizeof text));
  MemoryMapping m;
  ASSERT_TRUE(m.map(fd, 4096, 0).ok());
  ASSERT_TRUE(m.mapped());
  EXPECT_EQ(std::memcmp(m.data(), text, sizeof text), 0);
  MemoryMapping moved(std::move(m));
  EXPECT_FALSE(m.mapped());  // NOLINT(bugprone-use-after-move): the moved-from owner is empty
  EXPECT_EQ(moved.length(), 4096u);
  MemoryMapping assigned;
  assigned = std::move(moved);
  EXPECT_EQ(std::memcmp(assigned.data(), text, sizeof text), 0);
  assigned.reset();
  EXPECT_FALSE(assigned.mapped());
}

TEST(MemoryMapping, FailureCarriesErrno) {
  MemoryMapping m;
  const Status s = m.map(-1, 4096, 0);
  EXPECT_EQ(s.code, Errc::io);
  EXPECT_EQ(s.sys_errno, EBADF);
  EXPECT_FALSE(m.mapped());
}

TEST(KernelV4l2Device, ErrorsAreStatusesWithErrno) {
  KernelV4l2Device dev;
  v4l2_capability cap{};
  EXPECT_EQ(dev.query_capability(cap).code, Errc::bad_state);  // not open
  EXPECT_EQ(dev.wait_readable(10).code, Errc::bad_state);
  EXPECT_EQ(dev.map_buffer(0, 0, 4096).code, Errc::bad_state);
  const Status missing = dev.open("/dev/lrnav-no-such-video");
  EXPECT_EQ(missing.code, Errc::no_device);
  EXPECT_EQ(missing.sys_errno, ENOENT);
  ASSERT_TRUE(dev.open("/dev/null").ok());
  EXPECT_TRUE(dev.is_open());
  const Status s = dev.query_capability(cap);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.sys_errno, 0);
  dev.close();
  EXPECT_FALSE(dev.is_open());
  dev.close();  // twice is fine
}

TEST(ErrnoStatus, Mapping) {
  EXPECT_EQ(status_from_errno(ENODEV).code, Errc::no_device);
  EXPECT_EQ(status_from_errno(ENOENT).code, Errc::no_device);
  EXPECT_EQ(status_from_errno(EAGAIN).code, Errc::busy);
  EXPECT_EQ(status_from_errno(EINVAL).code, Errc::not_supported);
  EXPECT_EQ(status_from_errno(EIO).code, Errc::io);
  EXPECT_EQ(status_from_errno(EIO).sys_errno, EIO);
  EXPECT_STREQ(status_text(Status{Errc::timeout, 0}), "timeout");
}

}  // namespace
}  // namespace lrnav::v4l2
