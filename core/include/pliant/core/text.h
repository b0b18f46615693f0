// text.h — strict parsing of numbers from command-line and parameter text.
#pragma once

#include <string>

namespace pliant::core {

/// @brief Parse the whole of `text` as a double ("1e-3", "0.5", "inf", "nan" are numbers; "1x",
/// "" are not). Returns false when it is not a number. Range and finiteness are the caller's checks.
bool parse_double(const std::string& text, double& out);

/// @brief Parse the whole of `text` as a signed 64-bit integer.
bool parse_int(const std::string& text, long long& out);

}  // namespace pliant::core
