// SPDX-License-Identifier: MIT
#include "drivers/v4l2/frame_extractor.h"

#include <cstring>

#include "drivers/v4l2/fourcc.h"

namespace lrnav::v4l2 {

Status FrameExtractor::configure(uint32_t fourcc, uint32_t width, uint32_t height, uint32_t bytesperline,
                                 DecimateMode mode, bool keep_full) {
  if (!driver_supports(fourcc)) return Errc::not_supported;
  if (width < static_cast<uint32_t>(NavFrame::kWidth) || height < static_cast<uint32_t>(NavFrame::kHeight) ||
      width > 16384 || height > 16384)
    return Errc::invalid_argument;
  const int step = fourcc == kFourccYuyv ? 2 : 1;
  const uint32_t packed = width * static_cast<uint32_t>(step);
  if (!is_jpeg(fourcc) && bytesperline != 0 && bytesperline < packed) return Errc::invalid_argument;
  fourcc_ = fourcc;
  width_ = static_cast<int>(width);
  height_ = static_cast<int>(height);
  stride_ = static_cast<int>(bytesperline != 0 ? bytesperline : packed);
  mode_ = mode;
  keep_full_ = keep_full;
  full_valid_ = false;
  if (is_jpeg(fourcc)) {
    if (Status s = jpeg_.configure(width_, height_, NavFrame::kWidth, NavFrame::kHeight, keep_full); !s.ok())
      return s;
  }
  if (keep_full && !is_jpeg(fourcc)) {
    const size_t need = static_cast<size_t>(width) * height;
    if (need > full_capacity_) {
      full_ = std::make_unique<uint8_t[]>(need);
      full_capacity_ = need;
    }
  }
  return {};
}

Status FrameExtractor::copy_full(const GreyView& src) {
  if (!full_ || full_capacity_ < static_cast<size_t>(src.width) * src.height) return Errc::bad_state;
  for (int y = 0; y < src.height; ++y) {
    uint8_t* d = full_.get() + static_cast<ptrdiff_t>(y) * src.width;
    const uint8_t* s = src.data + static_cast<ptrdiff_t>(y) * src.stride;
    if (src.pixel_step == 1) {
      std::memcpy(d, s, static_cast<size_t>(src.width));
    } else {
      for (int x = 0; x < src.width; ++x) d[x] = s[x * src.pixel_step];
    }
  }
  full_valid_ = true;
  return {};
}

Status FrameExtractor::extract(const uint8_t* data, size_t bytesused, NavFrame& out) {
  if (fourcc_ == 0) return Errc::bad_state;
  if (data == nullptr) return Errc::invalid_argument;
  full_valid_ = false;
  if (is_jpeg(fourcc_)) {
    GreyView decoded{};
    if (Status s = jpeg_.decode(data, bytesused, decoded); !s.ok()) return s;
    jpeg_view_ = decoded;
    if (keep_full_) full_valid_ = true;
    return decimate(decoded, mode_, out);
  }
  const int step = fourcc_ == kFourccYuyv ? 2 : 1;
  const size_t need = static_cast<size_t>(stride_) * static_cast<size_t>(height_ - 1) +
                      static_cast<size_t>(width_) * static_cast<size_t>(step);
  if (bytesused < need) return Errc::corrupt;  // a short frame: the device lost data
  const GreyView view{data, width_, height_, stride_, step};
  if (keep_full_) {
    if (Status s = copy_full(view); !s.ok()) return s;
  }
  return decimate(view, mode_, out);
}

GreyView FrameExtractor::full_image() const {
  if (!full_valid_) return GreyView{};
  if (is_jpeg(fourcc_)) {
    return jpeg_view_;  // decoded at 1/1 when keep_full
  }
  return GreyView{full_.get(), width_, height_, width_, 1};
}

}  // namespace lrnav::v4l2
