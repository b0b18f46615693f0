// uv_sphere.h — test/benchmark helper: a closed UV-sphere triangle mesh.
#pragma once

#include <cmath>
#include <memory>

#include "pliant/core/shape.h"

namespace pliant::test {

/// @brief Closed UV sphere of radius r centred at the origin with `slices` × `stacks`
/// (2·slices·(stacks − 1) triangles), faces counter-clockwise seen from outside.
inline std::shared_ptr<core::TriangleMesh> uv_sphere(double r, int slices, int stacks) {
  const double pi = 3.14159265358979323846;
  auto m = std::make_shared<core::TriangleMesh>();
  m->vertices.emplace_back(0.0, 0.0, r);
  for (int i = 1; i < stacks; ++i) {
    const double th = pi * i / stacks;
    for (int j = 0; j < slices; ++j) {
      const double ph = 2.0 * pi * j / slices;
      m->vertices.emplace_back(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph), r * std::cos(th));
    }
  }
  m->vertices.emplace_back(0.0, 0.0, -r);
  const int south = int(m->vertices.size()) - 1;
  const auto id = [slices](int i, int j) { return 1 + (i - 1) * slices + (j % slices); };
  for (int j = 0; j < slices; ++j) m->faces.emplace_back(0, id(1, j), id(1, j + 1));
  for (int i = 1; i < stacks - 1; ++i)
    for (int j = 0; j < slices; ++j) {
      m->faces.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m->faces.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  for (int j = 0; j < slices; ++j) m->faces.emplace_back(south, id(stacks - 1, j + 1), id(stacks - 1, j));
  m->source = "uv_sphere";
  return m;
}

}  // namespace pliant::test
