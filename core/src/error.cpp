// error.cpp — the canonical one-line error message builder used with pliant::core::Error.
#include "pliant/core/error.h"

namespace pliant::core {

std::string format_error(const std::string& file, const std::string& field, const std::string& message) {
  std::string out;
  for (const std::string* part : {&file, &field, &message}) {
    if (part->empty()) continue;
    if (!out.empty()) out += ": ";
    out += *part;
  }
  return out;
}

}  // namespace pliant::core
