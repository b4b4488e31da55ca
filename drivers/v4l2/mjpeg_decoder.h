// SPDX-License-Identifier: MIT
// MJPEG frames to grey with TurboJPEG, at the smallest DCT scale still at least the frame
// size (jpeg_scale.h), into a buffer allocated once by configure(). A frame that fails to
// decode, or whose size differs from the configured one, is Errc::corrupt.
// Note: libjpeg-turbo keeps per-image work memory in its own pools (allocated inside the
// library while a frame decodes); this class allocates nothing after configure().
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>

#include "core/frame.h"
#include "core/status.h"
#include "drivers/v4l2/jpeg_scale.h"

namespace lrnav::v4l2 {

class MjpegDecoder {
 public:
  MjpegDecoder() = default;
  ~MjpegDecoder();
  MjpegDecoder(const MjpegDecoder&) = delete;
  MjpegDecoder& operator=(const MjpegDecoder&) = delete;
  MjpegDecoder(MjpegDecoder&& o) noexcept;
  MjpegDecoder& operator=(MjpegDecoder&& o) noexcept;

  // For width x height frames; full: decode at 1/1 (for recording full images), else at the
  // smallest scale >= min_width x min_height. Allocates; call before streaming starts.
  Status configure(int width, int height, int min_width, int min_height, bool full);
  // Decodes one frame; out views the internal buffer until the next decode.
  Status decode(const uint8_t* jpeg, size_t size, GreyView& out);

  // The scale configure() would use for width x height with TurboJPEG's own factors.
  static Result<ScaleFactor> scale_for(int width, int height, int min_width, int min_height);

  [[nodiscard]] ScaleFactor scale() const { return scale_; }
  [[nodiscard]] int out_width() const { return out_w_; }
  [[nodiscard]] int out_height() const { return out_h_; }
  // TurboJPEG's message for the last failure ("" if none).
  [[nodiscard]] const char* last_error() const { return error_; }

 private:
  void release();
  void* handle_ = nullptr;  // tjhandle
  std::unique_ptr<uint8_t[]> buf_;
  size_t capacity_ = 0;
  int width_ = 0, height_ = 0, out_w_ = 0, out_h_ = 0;
  ScaleFactor scale_{};
  char error_[96] = {};
};

}  // namespace lrnav::v4l2
