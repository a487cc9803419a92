// EXPECT_ERROR(statement, code): the statement throws a vks::Error carrying that code (a
// failure names the code it got, or that nothing or something else was thrown). Streams like
// any EXPECT_*: EXPECT_ERROR(f(), ErrorCode::BadInput) << "case " << i;
#pragma once

#include <gtest/gtest.h>

#include <exception>
#include <string>

#include "vkspline/core/error.hpp"

namespace vks::testing {

template <typename Statement>
::testing::AssertionResult throws_error(Statement&& statement, ErrorCode expected,
                                        const char* text) {
  try {
    statement();
  } catch (const Error& error) {
    if (error.code() == expected) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << text << " threw vks::Error(" << error_code_name(error.code()) << "), expected "
           << error_code_name(expected) << ": " << error.what();
  } catch (const std::exception& other) {
    return ::testing::AssertionFailure() << text << " threw another exception, expected vks::Error("
                                         << error_code_name(expected) << "): " << other.what();
  }
  return ::testing::AssertionFailure()
         << text << " threw nothing, expected vks::Error(" << error_code_name(expected) << ")";
}

}  // namespace vks::testing

#define EXPECT_ERROR(statement, code) \
  EXPECT_TRUE(::vks::testing::throws_error([&] { statement; }, code, #statement))
