// SPDX-License-Identifier: MIT
// Options shared by the camera subcommands (lrnav camera, lrnav record) and a log sink that
// writes driver messages to stderr.
#pragma once

#include <cstdio>
#include <string>

#include "drivers/v4l2/v4l2_camera.h"
#include "firmware/args.h"
#include "firmware/stderr_log.h"
#include "hal/log.h"

namespace lrnav::fw {

// Driver messages go to StderrLog (firmware/stderr_log.h): "<3>v4l2: message" lines.

// --device, --formats, --size, --fps, --buffers.
void declare_camera_options(Args& a, const char* default_fps);
// Reads them into cfg; prints a message naming the bad option and returns false on error.
bool read_camera_options(const Args& a, const char* command, v4l2::V4l2Config& cfg);

// lrnav camera's report of a probed camera (offer and choice); exit status 0 or 1.
int print_camera_report(const v4l2::V4l2Camera& cam, FILE* out);
// lrnav record's loop: starts cam, writes frames and frames.csv into the folder out (which
// exists); exit status 0, or 1 when the camera fails or gives no frame for give_up_s.
int record_frames(v4l2::V4l2Camera& cam, hal::Clock& clock, const std::string& out, long frames, int32_t timeout_ms,
                  double give_up_s);

// "GREY,YUYV,MJPG" -> request.formats. False (with the bad item in bad) when malformed.
bool parse_format_list(const char* text, v4l2::FormatRequest& req, char* bad, int bad_size);
// "640x480" -> width, height.
bool parse_size(const char* text, uint32_t& w, uint32_t& h);

}  // namespace lrnav::fw
