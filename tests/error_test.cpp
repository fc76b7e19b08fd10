// The error types: bad input and bad options are basin::Error (an expected answer a caller may handle), a
// broken internal invariant is not (a bug, which code catching Error must not swallow).
#include <gtest/gtest.h>

#include <stdexcept>
#include <type_traits>

#include "basin/error.hpp"

namespace basin {
namespace {

TEST(Error, BadInputKindsAreErrors) {
  EXPECT_TRUE((std::is_base_of_v<Error, IoError>));
  EXPECT_TRUE((std::is_base_of_v<Error, MeshError>));
  EXPECT_TRUE((std::is_base_of_v<Error, OptionError>));
  EXPECT_TRUE((std::is_base_of_v<Error, Cancelled>));
}

TEST(Error, InvariantErrorIsNotAnError) {
  EXPECT_FALSE((std::is_base_of_v<Error, InvariantError>))
      << "a bug must not look like an answer about the input";
  EXPECT_TRUE((std::is_base_of_v<std::logic_error, InvariantError>));
  bool caught_as_error = false, caught_as_invariant = false;
  try {
    try {
      throw InvariantError("watershed: a broken order");
    } catch (const Error&) {
      caught_as_error = true;
    }
  } catch (const InvariantError& e) {
    caught_as_invariant = true;
    EXPECT_STREQ(e.what(), "watershed: a broken order");
  }
  EXPECT_FALSE(caught_as_error);
  EXPECT_TRUE(caught_as_invariant);
}

}  // namespace
}  // namespace basin
