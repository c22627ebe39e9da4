#pragma once
// The one helper for expected exceptions: EXPECT_THROWS_MESSAGE(statement, Type, message) checks that
// `statement` throws a `Type` (or a class derived from it) whose what() is exactly one line and
// matches `message`: a string means "contains this text", anything else is a gMock string matcher
// (testing::StartsWith("--l2: "), testing::StrEq("..."), testing::AllOf(...)).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <type_traits>

namespace mortonplan::test {

/// A string becomes HasSubstr; a matcher is kept as it is.
template <class M>
auto message_matcher(M&& m) {
  if constexpr (std::is_convertible_v<M, std::string_view>) {
    return ::testing::HasSubstr(std::string(std::string_view(m)));
  } else {
    return ::testing::MatcherCast<std::string>(std::forward<M>(m));
  }
}

/// what() matches m and holds no line feed or carriage return (the project's errors are one line).
template <class M>
auto one_line_message(M&& m) {
  return ::testing::AllOf(message_matcher(std::forward<M>(m)), ::testing::Not(::testing::HasSubstr("\n")),
                          ::testing::Not(::testing::HasSubstr("\r")));
}

}  // namespace mortonplan::test

#define EXPECT_THROWS_MESSAGE(statement, Type, message) \
  EXPECT_THAT([&]() { statement; }, ::testing::ThrowsMessage<Type>(::mortonplan::test::one_line_message(message)))

#define ASSERT_THROWS_MESSAGE(statement, Type, message) \
  ASSERT_THAT([&]() { statement; }, ::testing::ThrowsMessage<Type>(::mortonplan::test::one_line_message(message)))
