// image.cpp — PNG encoding with zlib and slice rendering of D / S / SDF.
#include "pliant/core/image.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>

#include "pliant/core/error.h"
#include "pliant/core/trajectory.h"

namespace pliant::core {

void Image::set(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  std::uint8_t* p = &rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3];
  p[0] = r;
  p[1] = g;
  p[2] = b;
}

namespace {
void put_u32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s.push_back(char((v >> (8 * k)) & 0xFF));
}
void chunk(std::string& out, const char* type, const std::string& data) {
  put_u32(out, std::uint32_t(data.size()));
  std::string body(type, 4);
  body += data;
  out += body;
  put_u32(out, std::uint32_t(crc32(0L, reinterpret_cast<const Bytef*>(body.data()), uInt(body.size()))));
}
}  // namespace

std::string encode_png(const Image& im) {
  if (im.width <= 0 || im.height <= 0) throw Error("png: empty image");
  std::string raw;
  raw.reserve(std::size_t(im.height) * (std::size_t(im.width) * 3 + 1));
  for (int y = 0; y < im.height; ++y) {
    raw.push_back(0);  // filter: none
    raw.append(reinterpret_cast<const char*>(&im.rgb[std::size_t(y) * std::size_t(im.width) * 3]),
               std::size_t(im.width) * 3);
  }
  uLongf zlen = compressBound(uLong(raw.size()));
  std::string z(zlen, '\0');
  if (compress2(reinterpret_cast<Bytef*>(&z[0]), &zlen, reinterpret_cast<const Bytef*>(raw.data()), uLong(raw.size()),
                6) != Z_OK)
    throw Error("png: compression failed");
  z.resize(zlen);
  std::string out("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  put_u32(ihdr, std::uint32_t(im.width));
  put_u32(ihdr, std::uint32_t(im.height));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8-bit, RGB, deflate, no filter, no interlace
  chunk(out, "IHDR", ihdr);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", "");
  return out;
}

void write_png(const std::string& path, const Image& image) { write_text_file_atomic(path, encode_png(image)); }

namespace {
void heat(double t, std::uint8_t& r, std::uint8_t& g, std::uint8_t& b) {
  t = std::clamp(t, 0.0, 1.0);  // white → yellow → red
  r = 255;
  g = std::uint8_t(255 * (1.0 - 0.8 * t));
  b = std::uint8_t(255 * std::max(0.0, 1.0 - 2.0 * t));
}
}  // namespace

Image render_slice(const VoxelGrid& grid, const SignedDistanceField* sdf, const SliceRequest& req, int* layer_out) {
  const GridSpec& spec = grid.spec();
  if (req.axis < 0 || req.axis > 2) throw Error("slice: axis must be x, y or z");
  const int layer = int(std::floor((req.value - spec.origin[req.axis]) / spec.resolution));
  if (layer < 0 || layer >= spec.dims[req.axis]) {
    const char* names = "xyz";
    throw Error(format_error("--slice", std::string(1, names[req.axis]),
                             std::to_string(req.value) + " is outside the grid [" +
                                 std::to_string(spec.origin[req.axis]) + ", " +
                                 std::to_string(spec.max_corner()[req.axis]) + "]"));
  }
  if (layer_out) *layer_out = layer;
  const int ua = req.axis == 0 ? 1 : 0;  // horizontal axis of the picture
  const int va = req.axis == 2 ? 1 : 2;  // vertical axis (up)
  const int nu = spec.dims[ua], nv = spec.dims[va];
  const int ppv = std::max(1, req.pixels_per_voxel);
  const int panel = nu * ppv, gap = 4;
  Image im(3 * panel + 2 * gap, nv * ppv);
  double smax = 0.0, dmax = 1e-12;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const double s = grid.sensitivity(i);
    if (std::isfinite(s)) smax = std::max(smax, s);
    if (sdf) dmax = std::max(dmax, double(std::abs(sdf->at(i))));
  }
  for (int v = 0; v < nv; ++v)
    for (int u = 0; u < nu; ++u) {
      Eigen::Vector3i ijk;
      ijk[req.axis] = layer;
      ijk[ua] = u;
      ijk[va] = v;
      const std::size_t idx = spec.linear(ijk);
      const double d = grid.deformability(idx), s = grid.sensitivity(idx);
      std::uint8_t c[3][3];
      const std::uint8_t grey = std::uint8_t(std::lround(255.0 * d));
      c[0][0] = c[0][1] = c[0][2] = grey;
      if (std::isnan(s)) {
        c[1][0] = 255;
        c[1][1] = 0;
        c[1][2] = 255;
      } else if (std::isinf(s)) {
        c[1][0] = 120;
        c[1][1] = 0;
        c[1][2] = 0;
      } else
        heat(smax > 0 ? s / smax : 0.0, c[1][0], c[1][1], c[1][2]);
      if (sdf) {
        const double x = sdf->at(idx) / dmax;
        if (x < 0) {
          c[2][0] = std::uint8_t(255 * (1 + x));
          c[2][1] = std::uint8_t(255 * (1 + x));
          c[2][2] = 255;
        } else {
          c[2][0] = 255;
          c[2][1] = std::uint8_t(255 * (1 - x));
          c[2][2] = std::uint8_t(255 * (1 - x));
        }
      } else {
        c[2][0] = c[2][1] = c[2][2] = 200;
      }
      for (int p = 0; p < 3; ++p)
        for (int dy = 0; dy < ppv; ++dy)
          for (int dx = 0; dx < ppv; ++dx)
            im.set(p * (panel + gap) + u * ppv + dx, (nv - 1 - v) * ppv + dy, c[p][0], c[p][1], c[p][2]);
    }
  for (int y = 0; y < im.height; ++y)
    for (int g = 0; g < gap; ++g) {
      im.set(panel + g, y, 60, 60, 60);
      im.set(2 * panel + gap + g, y, 60, 60, 60);
    }
  return im;
}

}  // namespace pliant::core
