#pragma once
// One exception type for everything a user can get wrong. The message is one line that says what is
// wrong and what to do; the CLI prints it as "vocalip: <message>" and exits non-zero.
#include <stdexcept>
#include <string>

namespace vocalip {
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
}  // namespace vocalip
