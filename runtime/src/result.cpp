// result.cpp — error construction and names for the runtime's error codes.
#include "mien/result.hpp"

#include <cstdarg>
#include <cstdio>

namespace mien {

std::string_view errc_name(Errc e) noexcept {
  switch (e) {
    case Errc::Empty: return "empty";
    case Errc::Truncated: return "truncated";
    case Errc::Foreign: return "foreign";
    case Errc::Corrupt: return "corrupt";
    case Errc::ChecksumMismatch: return "checksum mismatch";
    case Errc::UnsupportedVersion: return "unsupported version";
    case Errc::Invalid: return "invalid";
    case Errc::CapacityExceeded: return "capacity exceeded";
    case Errc::InvalidArgument: return "invalid argument";
  }
  return "unknown";
}

Error make_error(Errc code, const char* fmt, ...) noexcept {
  Error e;
  e.code = code;
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(e.message, sizeof e.message, fmt, args);
  va_end(args);
  return e;
}

}  // namespace mien
