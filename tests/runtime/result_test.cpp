// tests/runtime/result_test.cpp — how the runtime reports outcomes: a Status (Result<void>)
// is success by default and a failure when made from an Error, which keeps its code and
// one-line message; every error code has a name.
#include <gtest/gtest.h>

#include <string_view>
#include <type_traits>

#include "mien/result.hpp"

namespace mien {
namespace {

Status refuse_odd(int n) noexcept {
  if (n % 2 != 0) return make_error(Errc::InvalidArgument, "n = %d is odd", n);
  return {};
}

TEST(Status, SuccessHasNoErrorAndFailureKeepsCodeAndMessage) {
  static_assert(std::is_same_v<Status, Result<void>>);
  const Status good = refuse_odd(4);
  EXPECT_TRUE(good.ok());
  EXPECT_TRUE(static_cast<bool>(good));
  const Status bad = refuse_odd(3);
  EXPECT_FALSE(bad.ok());
  EXPECT_FALSE(static_cast<bool>(bad));
  EXPECT_EQ(bad.error().code, Errc::InvalidArgument);
  EXPECT_EQ(bad.error().what(), "n = 3 is odd");
  const Status copy = bad;
  EXPECT_FALSE(copy.ok());
  EXPECT_EQ(copy.error().what(), "n = 3 is odd");
}

TEST(Status, EveryErrorCodeIsAFailureWithAName) {
  for (int c = static_cast<int>(Errc::Empty); c <= static_cast<int>(Errc::InvalidArgument); ++c) {
    const auto code = static_cast<Errc>(c);
    EXPECT_NE(errc_name(code), "unknown") << c;
    const Status s = make_error(code, "refused");
    EXPECT_FALSE(s.ok()) << errc_name(code);
    EXPECT_EQ(s.error().code, code);
  }
  EXPECT_EQ(errc_name(static_cast<Errc>(0)), "unknown") << "0 is not an error code";
}

}  // namespace
}  // namespace mien
