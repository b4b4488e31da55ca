// SPDX-License-Identifier: MIT
#include "drivers/v4l2/mjpeg_decoder.h"

#include <turbojpeg.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <utility>

namespace lrnav::v4l2 {

MjpegDecoder::~MjpegDecoder() { release(); }

MjpegDecoder::MjpegDecoder(MjpegDecoder&& o) noexcept
    : handle_(std::exchange(o.handle_, nullptr)),
      buf_(std::move(o.buf_)),
      capacity_(std::exchange(o.capacity_, 0)),
      width_(o.width_),
      height_(o.height_),
      out_w_(o.out_w_),
      out_h_(o.out_h_),
      scale_(o.scale_) {}

MjpegDecoder& MjpegDecoder::operator=(MjpegDecoder&& o) noexcept {
  if (this != &o) {
    release();
    handle_ = std::exchange(o.handle_, nullptr);
    buf_ = std::move(o.buf_);
    capacity_ = std::exchange(o.capacity_, 0);
    width_ = o.width_;
    height_ = o.height_;
    out_w_ = o.out_w_;
    out_h_ = o.out_h_;
    scale_ = o.scale_;
  }
  return *this;
}

void MjpegDecoder::release() {
  if (handle_ != nullptr) tjDestroy(static_cast<tjhandle>(handle_));
  handle_ = nullptr;
}

Result<ScaleFactor> MjpegDecoder::scale_for(int width, int height, int min_width, int min_height) {
  int n = 0;
  const tjscalingfactor* tf = tjGetScalingFactors(&n);
  std::array<ScaleFactor, 32> factors{};
  if (tf == nullptr || n <= 0) n = 0;
  if (n > static_cast<int>(factors.size())) n = static_cast<int>(factors.size());
  for (int i = 0; i < n; ++i) factors[static_cast<size_t>(i)] = {tf[i].num, tf[i].denom};
  if (n == 0) {
    factors[0] = {1, 1};
    n = 1;
  }
  return choose_jpeg_scale(factors.data(), n, width, height, min_width, min_height);
}

Status MjpegDecoder::configure(int width, int height, int min_width, int min_height, bool full) {
  if (width <= 0 || height <= 0) return Errc::invalid_argument;
  if (handle_ == nullptr) {
    handle_ = tjInitDecompress();
    if (handle_ == nullptr) {
      std::snprintf(error_, sizeof error_, "%s", tjGetErrorStr2(nullptr));
      return Errc::io;
    }
  }
  ScaleFactor chosen{1, 1};
  if (!full) {
    Result<ScaleFactor> r = scale_for(width, height, min_width, min_height);
    if (!r.ok()) return r.status();
    chosen = *r;
  }
  const int ow = scaled(width, chosen), oh = scaled(height, chosen);
  const size_t need = static_cast<size_t>(ow) * static_cast<size_t>(oh);
  if (need > capacity_) {
    buf_ = std::make_unique<uint8_t[]>(need);
    capacity_ = need;
  }
  width_ = width;
  height_ = height;
  out_w_ = ow;
  out_h_ = oh;
  scale_ = chosen;
  error_[0] = '\0';
  return {};
}

Status MjpegDecoder::decode(const uint8_t* jpeg, size_t size, GreyView& out) {
  if (handle_ == nullptr || !buf_) return Errc::bad_state;
  if (jpeg == nullptr || size < 4 || jpeg[0] != 0xFF || jpeg[1] != 0xD8) {
    std::snprintf(error_, sizeof error_, "no JPEG start-of-image marker");
    return Errc::corrupt;
  }
  tjhandle h = static_cast<tjhandle>(handle_);
  int w = 0, hgt = 0, subsamp = 0, colorspace = 0;
  if (tjDecompressHeader3(h, jpeg, static_cast<unsigned long>(size), &w, &hgt, &subsamp, &colorspace) != 0) {
    std::snprintf(error_, sizeof error_, "%s", tjGetErrorStr2(h));
    return Errc::corrupt;
  }
  if (w != width_ || hgt != height_) {
    std::snprintf(error_, sizeof error_, "frame is %dx%d, stream is %dx%d", w, hgt, width_, height_);
    return Errc::corrupt;
  }
  // Any warning (truncated data, bad Huffman code) counts as corruption: such frames are
  // partly grey filler and would mislead the measures.
  if (tjDecompress2(h, jpeg, static_cast<unsigned long>(size), buf_.get(), out_w_, out_w_, out_h_, TJPF_GRAY,
                    TJFLAG_FASTDCT | TJFLAG_STOPONWARNING) != 0) {
    std::snprintf(error_, sizeof error_, "%s", tjGetErrorStr2(h));
    return Errc::corrupt;
  }
  out = GreyView{buf_.get(), out_w_, out_h_, out_w_, 1};
  return {};
}

}  // namespace lrnav::v4l2
