// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <filesystem>

#include "drivers/file/file_camera.h"
#include "drivers/file/frame_dir.h"
#include "temp_dir.h"

namespace lrnav::drv {
namespace {

using test::gradient;
using test::pgm_p5;
using test::TempDir;

TEST(FrameDir, ListsImageFilesInNameOrder) {
  TempDir d;
  const auto img = pgm_p5(32, 24, 255, gradient(32, 24));
  for (const char* n : {"frame_0002.pgm", "frame_0000.pgm", "frame_0001.JPG", "b.jpeg", "notes.txt",
                        "truth.csv", ".pgm", "frame_0003.ppm"})
    d.write(n, img);
  std::filesystem::create_directories(d.file("sub.pgm"));  // a folder is not a frame
  std::vector<std::string> files;
  std::string err;
  ASSERT_TRUE(list_frame_files(d.path(), files, err).ok()) << err;
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(std::filesystem::path(f).filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{"b.jpeg", "frame_0000.pgm", "frame_0001.JPG", "frame_0002.pgm",
                                             "frame_0003.ppm"}));
}

TEST(FrameDir, MissingFolderOrAFileIsAnError) {
  TempDir d;
  std::vector<std::string> files;
  std::string err;
  EXPECT_EQ(list_frame_files(d.file("nope"), files, err).code, Errc::io);
  EXPECT_NE(err.find("nope"), std::string::npos) << err;
  const std::string f = d.write("x.pgm", "P5");
  EXPECT_EQ(list_frame_files(f, files, err).code, Errc::io);
  EXPECT_NE(err.find("not a directory"), std::string::npos) << err;
  ASSERT_TRUE(list_frame_files(d.path(), files, err).ok());
}

TEST(FileCamera, PlaysTheFolderAndReportsCorruptFrames) {
  TempDir d;
  d.write("f0.pgm", pgm_p5(160, 120, 255, gradient(160, 120)));
  d.write("f1.pgm", "P5\n160 120\n255\n\x01\x02");  // truncated
  d.write("f2.pgm", pgm_p5(160, 120, 255, gradient(160, 120)));
  FileCamera cam({d.path(), 4.0, 1000, DecimateMode::pick, false});
  ASSERT_TRUE(cam.start().ok()) << cam.last_error();
  EXPECT_EQ(cam.status().state, hal::CameraState::streaming);
  hal::CapturedFrame fr;
  ASSERT_TRUE(cam.next_frame(fr, 100).ok());
  EXPECT_EQ(fr.sequence, 0u);
  EXPECT_EQ(fr.t_us, 1000);
  EXPECT_EQ(cam.next_frame(fr, 100).code, Errc::corrupt);
  EXPECT_NE(cam.last_error().find("f1.pgm"), std::string::npos) << cam.last_error();
  EXPECT_NE(cam.last_error().find("truncated"), std::string::npos) << cam.last_error();
  ASSERT_TRUE(cam.next_frame(fr, 100).ok());
  EXPECT_EQ(fr.sequence, 2u) << "the corrupt frame's number is used up";
  EXPECT_EQ(fr.t_us, 1000 + 500000);
  EXPECT_EQ(cam.next_frame(fr, 100).code, Errc::disconnected);
  EXPECT_EQ(cam.status().state, hal::CameraState::closed);
  EXPECT_EQ(cam.status().frames, 2u);
  EXPECT_EQ(cam.status().corrupt, 1u);
}

TEST(FileCamera, EmptyOrMissingFolderFailsToStart) {
  TempDir d;
  FileCamera empty({d.path()});
  EXPECT_EQ(empty.start().code, Errc::not_supported);
  EXPECT_NE(empty.last_error().find("no image files"), std::string::npos);
  FileCamera missing({d.file("gone")});
  EXPECT_EQ(missing.start().code, Errc::io);
  EXPECT_EQ(missing.status().state, hal::CameraState::failed);
  hal::CapturedFrame fr;
  EXPECT_EQ(missing.next_frame(fr, 10).code, Errc::bad_state);
}

TEST(FileCamera, LoopsWhenAsked) {
  TempDir d;
  d.write("a.pgm", pgm_p5(32, 24, 255, gradient(32, 24)));
  FileCamera cam({d.path(), 10.0, 0, DecimateMode::area, true});
  ASSERT_TRUE(cam.start().ok());
  hal::CapturedFrame fr;
  for (int k = 0; k < 3; ++k) ASSERT_TRUE(cam.next_frame(fr, 10).ok());
  EXPECT_EQ(fr.t_us, 200000);
}

}  // namespace
}  // namespace lrnav::drv
