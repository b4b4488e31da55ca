// SPDX-License-Identifier: MIT
// A minimal PNG encoder for the report's inline frames: 8-bit grey (colour type 0) or RGB
// (colour type 2), filter 0 on every row, the image data as a zlib stream of stored
// (uncompressed) deflate blocks with its Adler-32, every chunk with its CRC-32 (IEEE, the
// one core/flight_record.h computes). Frames are 32x24, so compression would save nothing
// worth a deflate implementation.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace lrnav::report {

uint32_t adler32(const uint8_t* data, size_t n);

// The zlib stream (RFC 1950) of `data` in stored deflate blocks (RFC 1951 BTYPE=00).
std::vector<uint8_t> zlib_stored(const std::vector<uint8_t>& data);

// channels: 1 (grey) or 3 (RGB); pixels row-major, width*height*channels bytes.
// Returns an empty vector when the sizes do not match.
std::vector<uint8_t> encode_png(const uint8_t* pixels, int width, int height, int channels);

std::string base64(const std::vector<uint8_t>& bytes);

// "data:image/png;base64,..."
std::string png_data_uri(const uint8_t* pixels, int width, int height, int channels);

}  // namespace lrnav::report
