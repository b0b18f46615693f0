// progress.h — the text progress bar `pliant sweep` and `pliant pipeline` draw on stderr.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace pliant::tools {

/// @brief Redraw "\r[#####     ] done/total SUFFIX" on stderr; a newline once done == total.
inline void draw_progress_bar(std::size_t done, std::size_t total, const std::string& suffix = "") {
  const int width = 40, fill = total ? int(width * done / total) : width;
  std::fprintf(stderr, "\r[%s%s] %zu/%zu%s%s", std::string(std::size_t(fill), '#').c_str(),
               std::string(std::size_t(width - fill), ' ').c_str(), done, total, suffix.empty() ? "" : " ",
               suffix.c_str());
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

}  // namespace pliant::tools
