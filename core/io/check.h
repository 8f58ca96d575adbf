#pragma once
// TS_CHECK: broken invariants abort with a message (programming errors, not
// bad input; bad input returns a Status). Active in every build type.

#include <cstdlib>
#include <iostream>
#include <sstream>

namespace trisense::core::internal {

class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* condition) {
    stream_ << file << ":" << line << ": check failed: " << condition << " ";
  }
  [[noreturn]] ~CheckFailure() {
    std::cerr << stream_.str() << std::endl;
    std::abort();
  }
  std::ostream& stream() { return stream_; }

 private:
  std::ostringstream stream_;
};

}  // namespace trisense::core::internal

#define TS_CHECK(condition) \
  if (condition) {          \
  } else                    \
    ::trisense::core::internal::CheckFailure(__FILE__, __LINE__, #condition).stream()
