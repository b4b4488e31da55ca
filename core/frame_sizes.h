// SPDX-License-Identifier: MIT
// The frame sizes the core is instantiated for. A measure's .cpp file defines its
// template and instantiates it with LRNAV_FOR_EACH_FRAME_SIZE(MACRO).
// 32x24 is the firmware size; the others serve the resolution study (section 8.6).
#pragma once

#define LRNAV_FOR_EACH_FRAME_SIZE(M) M(64, 48) M(32, 24) M(16, 12) M(8, 6)
