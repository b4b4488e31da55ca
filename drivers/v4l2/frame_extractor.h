// SPDX-License-Identifier: MIT
// One captured buffer to one NavFrame, touching only the pixels the frame needs: GREY and
// the Y samples of YUYV (pixel_step 2) are decimated in place in the mapped buffer; MJPEG is
// decoded at a reduced DCT scale into a preallocated buffer, then decimated. With keep_full
// the whole grey image is kept as well (lrnav record --full).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "core/decimate.h"
#include "core/frame.h"
#include "core/status.h"
#include "drivers/v4l2/mjpeg_decoder.h"

namespace lrnav::v4l2 {

class FrameExtractor {
 public:
  // Allocates what the format needs; call before streaming starts. bytesperline 0 means packed.
  Status configure(uint32_t fourcc, uint32_t width, uint32_t height, uint32_t bytesperline, DecimateMode mode,
                   bool keep_full);
  // Errc::corrupt: a buffer too short for the format, or an MJPEG frame that does not decode.
  Status extract(const uint8_t* data, size_t bytesused, NavFrame& out);

  // The whole grey image of the last extracted frame (keep_full only; else an invalid view).
  [[nodiscard]] GreyView full_image() const;
  [[nodiscard]] const MjpegDecoder& decoder() const { return jpeg_; }
  [[nodiscard]] uint32_t fourcc() const { return fourcc_; }

 private:
  Status copy_full(const GreyView& src);
  uint32_t fourcc_ = 0;
  int width_ = 0, height_ = 0, stride_ = 0;
  DecimateMode mode_ = DecimateMode::pick;
  bool keep_full_ = false;
  MjpegDecoder jpeg_;
  std::unique_ptr<uint8_t[]> full_;
  size_t full_capacity_ = 0;
  bool full_valid_ = false;
  GreyView jpeg_view_{};
};

}  // namespace lrnav::v4l2
