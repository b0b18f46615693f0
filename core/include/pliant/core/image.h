// image.h — RGB images, colour maps and a PNG writer (zlib), for grid slices (`pliant inspect --slice`).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pliant/core/grid.h"
#include "pliant/core/sdf.h"

namespace pliant::core {

/// @brief 8-bit RGB image, row-major, top row first.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(std::size_t(w) * std::size_t(h) * 3, 255) {}
  void set(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b);
};

/// @brief Encode as PNG (8-bit RGB). @throws Error when the file cannot be written.
void write_png(const std::string& path, const Image& image);
/// @brief PNG bytes (for tests).
std::string encode_png(const Image& image);

/// @brief Draw upper-case text with the built-in 5×7 font (`scale` pixels per font pixel).
/// (x, y) is the top-left corner; each character advances 6·scale pixels.
void draw_text(Image& image, int x, int y, const std::string& text, std::uint8_t r, std::uint8_t g, std::uint8_t b,
               int scale = 1);
int text_width(const std::string& text, int scale = 1);

/// @brief Axis-aligned slice request: axis 0/1/2 = x/y/z, world coordinate `value`.
struct SliceRequest {
  int axis = 2;
  double value = 0.0;
  int pixels_per_voxel = 4;
};

/// @brief Three panels side by side: D (grey, black = rigid, white = free), S (heat, NaN magenta,
/// +inf dark red), SDF (blue inside, red outside, contour at 0). Returns the voxel layer used.
Image render_slice(const VoxelGrid& grid, const SignedDistanceField* sdf, const SliceRequest& req,
                   int* layer = nullptr);

}  // namespace pliant::core
