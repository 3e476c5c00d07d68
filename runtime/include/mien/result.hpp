// mien/result.hpp — how the runtime reports failure without exceptions: an error
// code plus a human-readable message in a fixed buffer (no allocation), Result<T>,
// holding either a value or such an error, and Status (Result<void>) for calls that
// only succeed or fail.
#pragma once

#include <cstddef>
#include <cstdint>
#include <new>
#include <string_view>
#include <type_traits>
#include <utility>

namespace mien {

// Every code is a failure (success is a Status or Result that is ok()). Values start
// at 1 and never change meaning.
enum class Errc : std::uint8_t {
  Empty = 1,           // the blob has no bytes
  Truncated,           // shorter than its own header says / than any bank can be
  Foreign,             // not a mien bank (wrong file identifier)
  Corrupt,             // FlatBuffers verification failed (offsets, sizes, alignment)
  ChecksumMismatch,    // structure is sound but the bytes changed (bit flip, edit)
  UnsupportedVersion,  // format_version this runtime does not know
  Invalid,             // well-formed but violates a bank rule (e.g. keyframe length)
  CapacityExceeded,    // more controls / map entries than the fixed capacity
  InvalidArgument,     // a caller's argument is unusable (empty span, bad index, ...)
};

std::string_view errc_name(Errc e) noexcept;

struct Error {
  Errc code = Errc::Invalid;  // set by make_error
  char message[192] = {};  // NUL-terminated, one line

  std::string_view what() const noexcept { return message; }
};

// Builds an Error with a printf-style message (truncated to fit; never allocates).
Error make_error(Errc code, const char* fmt, ...) noexcept
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

template <class T>
class [[nodiscard]] Result {
  static_assert(!std::is_reference_v<T>);

 public:
  Result(T value) noexcept(std::is_nothrow_move_constructible_v<T>) : ok_(true) {  // NOLINT
    new (&storage_.value) T(std::move(value));
  }
  Result(Error error) noexcept : ok_(false) { new (&storage_.error) Error(error); }  // NOLINT
  Result(const Result& o) : ok_(o.ok_) {
    if (ok_) new (&storage_.value) T(o.storage_.value);
    else new (&storage_.error) Error(o.storage_.error);
  }
  Result(Result&& o) noexcept(std::is_nothrow_move_constructible_v<T>) : ok_(o.ok_) {
    if (ok_) new (&storage_.value) T(std::move(o.storage_.value));
    else new (&storage_.error) Error(o.storage_.error);
  }
  Result& operator=(const Result&) = delete;
  Result& operator=(Result&&) = delete;
  ~Result() {
    if (ok_) storage_.value.~T();
  }

  bool ok() const noexcept { return ok_; }
  explicit operator bool() const noexcept { return ok_; }

  // Precondition: ok(). (The runtime has no exceptions; check ok() first.)
  T& value() & noexcept { return storage_.value; }
  const T& value() const& noexcept { return storage_.value; }
  T&& value() && noexcept { return std::move(storage_.value); }
  T* operator->() noexcept { return &storage_.value; }
  const T* operator->() const noexcept { return &storage_.value; }

  // Precondition: !ok().
  const Error& error() const noexcept { return storage_.error; }

 private:
  union Storage {
    Storage() noexcept {}
    ~Storage() {}
    T value;
    Error error;
  } storage_;
  bool ok_;
};

// Success, or an Error: what a call that yields nothing else returns. A
// default-constructed Status (`return {};`) is success; an Error converts to a failure.
template <>
class [[nodiscard]] Result<void> {
 public:
  Result() noexcept = default;
  Result(Error error) noexcept : error_(error), ok_(false) {}  // NOLINT

  bool ok() const noexcept { return ok_; }
  explicit operator bool() const noexcept { return ok_; }

  // Precondition: !ok().
  const Error& error() const noexcept { return error_; }

 private:
  Error error_{};
  bool ok_ = true;
};

using Status = Result<void>;

}  // namespace mien
