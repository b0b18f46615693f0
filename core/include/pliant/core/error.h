// error.h — the one exception type pliant throws at load/config time.
// Messages name the file, the field (as a YAML path) and the offending value,
// so the CLI can print them as a single line.
#pragma once

#include <stdexcept>
#include <string>

namespace pliant::core {

/// @brief Configuration / input error. what() is one line: "FILE: FIELD: problem".
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// @brief Build the canonical message "file: field: message" (empty parts are skipped).
std::string format_error(const std::string& file, const std::string& field, const std::string& message);

}  // namespace pliant::core
