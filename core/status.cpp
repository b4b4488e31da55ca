// SPDX-License-Identifier: MIT
#include "core/status.h"

namespace lrnav {

const char* errc_name(Errc e) {
  switch (e) {
    case Errc::ok: return "ok";
    case Errc::invalid_argument: return "invalid argument";
    case Errc::io: return "i/o error";
    case Errc::timeout: return "timeout";
    case Errc::no_device: return "no device";
    case Errc::not_supported: return "not supported";
    case Errc::corrupt: return "corrupt data";
    case Errc::busy: return "busy";
    case Errc::overflow: return "overflow";
    case Errc::disconnected: return "disconnected";
    case Errc::bad_state: return "bad state";
  }
  return "unknown";
}

}  // namespace lrnav
