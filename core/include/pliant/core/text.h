// text.h — strict parsing of numbers from command-line and parameter text.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace pliant::core {

/// @brief Parse the whole of `text` as a double ("1e-3", "0.5", "inf", "nan" are numbers; "1x",
/// "" are not). Returns false when it is not a number. Range and finiteness are the caller's checks.
bool parse_double(const std::string& text, double& out);

/// @brief Parse the whole of `text` as a signed 64-bit integer.
bool parse_int(const std::string& text, long long& out);

/// @brief The bytes of a file. @throws Error "PATH: cannot open file for reading" / "PATH: read error".
std::string read_file(const std::string& path);

/// @brief Parse "key=value" items of a command-line option (a later key wins).
/// @throws Error "OPTION: ITEM: expected key=value" for an item without '=' or with an empty key.
std::map<std::string, std::string> parse_key_values(const std::vector<std::string>& items,
                                                    const std::string& option = "--set");

/// @brief The text as one line: newlines become spaces, trailing spaces are dropped (assimp, YAML
/// and gRPC messages may span lines; the CLI prints exactly one error line).
std::string one_line(std::string text);

/// @brief Run a command-line program's body; an exception becomes the single line
/// "PROGRAM: error: MESSAGE" on stderr and exit status 1 (`oom_hint` is appended to out-of-memory).
int run_reporting_errors(const char* program, const std::function<int()>& body, const char* oom_hint = "");

}  // namespace pliant::core
