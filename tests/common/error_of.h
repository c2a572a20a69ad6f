#pragma once
// The message of the error a call throws, for tests that check what an error names.

#include <exception>
#include <string>

namespace nbv::test {

/// Runs `call` and returns the what() of the `E` it throws, or "no error" when it returns
/// (any other exception passes through and fails the test).
template <typename E = std::exception, typename Call>
std::string ErrorOf(Call&& call) {
  try {
    call();
  } catch (const E& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace nbv::test
