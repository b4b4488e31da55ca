// SPDX-License-Identifier: MIT
// Camera driver: one 640x480 capture buffer to one 32x24 frame (issue 5 budget: <= 5 us for
// GREY or YUYV, <= 300 us for MJPEG). The buffers are what the driver sees in the mmap ring;
// the MJPEG frame is a noisy textured picture compressed like a webcam does (4:2:2, q 80),
// with variants of quality, noise and subsampling (the cost follows the compressed size).
#include <benchmark/benchmark.h>
#include <turbojpeg.h>

#include <cstdint>
#include <cstdio>
#include <vector>

#include "drivers/v4l2/fourcc.h"
#include "drivers/v4l2/frame_extractor.h"

namespace {

using namespace lrnav;
using namespace lrnav::v4l2;

constexpr int kW = 640, kH = 480;

// A corridor-like picture: bright ceiling band, darker walls, vertical door edges, floor
// gradient, plus uniform sensor noise of +-noise grey levels (xorshift). noise 4 gives
// sigma 2.6, about the sensor noise of the corridor renders (sigma 2.5).
std::vector<uint8_t> scene(int noise = 4) {
  std::vector<uint8_t> img(static_cast<size_t>(kW) * kH);
  uint32_t s = 2463534242u;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      s ^= s << 13;
      s ^= s >> 17;
      s ^= s << 5;
      int v = y < 120 ? 200 - y / 2 : (y < 360 ? 120 + ((x / 53) % 3) * 25 : 60 + (y - 360) / 2);
      if (x % 160 < 6) v -= 60;
      if (noise > 0) v += static_cast<int>(s % static_cast<uint32_t>(2 * noise + 1)) - noise;
      img[static_cast<size_t>(y) * kW + x] = static_cast<uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
    }
  return img;
}

std::vector<uint8_t> to_yuyv(const std::vector<uint8_t>& grey) {
  std::vector<uint8_t> out(grey.size() * 2);
  for (size_t i = 0; i < grey.size(); ++i) {
    out[2 * i] = grey[i];
    out[2 * i + 1] = 128;
  }
  return out;
}

std::vector<uint8_t> to_jpeg(const std::vector<uint8_t>& grey, int subsamp, int quality) {
  std::vector<uint8_t> rgb(grey.size() * 3);
  for (size_t i = 0; i < grey.size(); ++i) rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = grey[i];
  tjhandle h = tjInitCompress();
  unsigned char* out = nullptr;
  unsigned long size = 0;
  std::vector<uint8_t> jpeg;
  if (h && tjCompress2(h, rgb.data(), kW, kW * 3, kH, TJPF_RGB, &out, &size, subsamp, quality, 0) == 0)
    jpeg.assign(out, out + size);
  if (out) tjFree(out);
  if (h) tjDestroy(h);
  return jpeg;
}

void run(benchmark::State& state, uint32_t fourcc, const std::vector<uint8_t>& buf, DecimateMode mode,
         bool full = false) {
  FrameExtractor fx;
  if (!fx.configure(fourcc, kW, kH, 0, mode, full).ok() || buf.empty()) {
    state.SkipWithError("configure failed");
    return;
  }
  NavFrame f;
  for (auto _ : state) {
    if (!fx.extract(buf.data(), buf.size(), f).ok()) {
      state.SkipWithError("extract failed");
      return;
    }
    benchmark::DoNotOptimize(f.px.data());
    benchmark::ClobberMemory();
  }
  state.counters["bytes_in"] = static_cast<double>(buf.size());
}

void BM_Camera_Grey640x480_Pick(benchmark::State& state) {
  static const std::vector<uint8_t> buf = scene();
  run(state, kFourccGrey, buf, DecimateMode::pick);
}
void BM_Camera_Yuyv640x480_Pick(benchmark::State& state) {
  static const std::vector<uint8_t> buf = to_yuyv(scene());
  run(state, kFourccYuyv, buf, DecimateMode::pick);
}
void BM_Camera_Grey640x480_Area(benchmark::State& state) {
  static const std::vector<uint8_t> buf = scene();
  run(state, kFourccGrey, buf, DecimateMode::area);
}
void BM_Camera_Yuyv640x480_Area(benchmark::State& state) {
  static const std::vector<uint8_t> buf = to_yuyv(scene());
  run(state, kFourccYuyv, buf, DecimateMode::area);
}
// Args: quality, noise (+- grey levels), chroma subsampling (0: 4:2:2 as UVC webcams, 1: 4:2:0).
void BM_Camera_Mjpeg640x480(benchmark::State& state) {
  const std::vector<uint8_t> buf = to_jpeg(scene(static_cast<int>(state.range(1))),
                                           state.range(2) ? TJSAMP_420 : TJSAMP_422, static_cast<int>(state.range(0)));
  run(state, kFourccMjpeg, buf, DecimateMode::pick);
}
// For comparison: decoding the whole image at 1/1 (what lrnav record --full does).
void BM_Camera_Mjpeg640x480_FullDecode(benchmark::State& state) {
  const std::vector<uint8_t> buf = to_jpeg(scene(4), TJSAMP_422, 80);
  run(state, kFourccMjpeg, buf, DecimateMode::pick, true);
}

BENCHMARK(BM_Camera_Grey640x480_Pick);
BENCHMARK(BM_Camera_Yuyv640x480_Pick);
BENCHMARK(BM_Camera_Grey640x480_Area);
BENCHMARK(BM_Camera_Yuyv640x480_Area);
BENCHMARK(BM_Camera_Mjpeg640x480)
    ->ArgNames({"q", "noise", "420"})
    ->Args({80, 4, 0})
    ->Args({80, 0, 0})
    ->Args({80, 6, 0})
    ->Args({90, 4, 0})
    ->Args({80, 4, 1});
BENCHMARK(BM_Camera_Mjpeg640x480_FullDecode);

}  // namespace
