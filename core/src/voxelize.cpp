// voxelize.cpp — solid voxelization of placed shapes (analytic for primitives, ray-parity voting
// for meshes), the robust point-inside test (generalized winding number for meshes) and
// voxelize_body, which turns a shape into voxel-centre points in its own frame.
//
// Boundary rule for primitives: the solids are closed sets. A local point q is inside a box when
// |q_i| <= size_i/2, a sphere when |q| <= r, a cylinder when |q_xy| <= r and |q_z| <= h/2, each
// with a relative slack of 1e-9 so that centres lying on the surface in exact arithmetic stay
// inside after the rounding of the pose transform.
//
// Meshes: for each axis the grid's voxel-centre columns (restricted to the mesh's world bounds)
// are cast as rays, slightly jittered (1e-5 .. 1e-4 voxel, deterministic) so that they do not run
// exactly through the vertices of meshes with "round" coordinates. Triangles are scattered onto the
// columns covered by their projected bounding boxes, so the cost is O(columns + crossings) rather
// than O(columns x triangles). The ray/triangle test is watertight: each edge function is evaluated
// in one canonical vertex order (so the two triangles of a shared edge see exactly opposite values)
// and exact zeros are resolved by a top-left rule. A voxel centre is inside for a ray when an odd
// number of crossings lies before it. A ray with an odd total went through a hole and abstains.
// A voxel is inside the solid when a strict majority of its voting rays (3 * rays_per_axis minus
// the abstentions) say so; ties are settled by the generalized winding number (within a work
// budget). A small hole thus spoils only the rays through it, and those do not even vote.
#include "pliant/core/voxelize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

#include "pliant/core/error.h"

namespace pliant::core {
namespace {

constexpr double kSlack = 1e-9;      // relative boundary slack of the analytic inside tests
constexpr int kMaxRaysPerAxis = 64;  // 3 * 64 votes fit in a uint8
constexpr double kPi = 3.14159265358979323846;
constexpr double kWindingBudget = 1e7;  // max (undecided voxels x triangles) settled by winding number

bool inside_local(const Shape& s, const Eigen::Vector3d& q) {
  switch (s.kind) {
    case Shape::Kind::Box: {
      const Eigen::Vector3d half = 0.5 * (1.0 + kSlack) * s.size;
      return std::abs(q.x()) <= half.x() && std::abs(q.y()) <= half.y() && std::abs(q.z()) <= half.z();
    }
    case Shape::Kind::Sphere:
      return s.radius >= 0.0 && q.squaredNorm() <= s.radius * s.radius * (1.0 + 2.0 * kSlack);
    case Shape::Kind::Cylinder:
      return s.radius >= 0.0 && q.x() * q.x() + q.y() * q.y() <= s.radius * s.radius * (1.0 + 2.0 * kSlack) &&
             std::abs(q.z()) <= 0.5 * (1.0 + kSlack) * s.height;
    case Shape::Kind::Mesh:
      break;
  }
  return false;
}

/// Generalized winding number of a closed (or nearly closed) mesh at q, by the
/// Van Oosterom–Strackee solid angle of each triangle. ~±1 inside, ~0 outside.
double winding_number(const std::vector<Eigen::Vector3d>& vertices, const std::vector<Eigen::Vector3i>& faces,
                      const Eigen::Vector3d& q) {
  double total = 0.0;
  for (const Eigen::Vector3i& f : faces) {
    const Eigen::Vector3d a = vertices[std::size_t(f[0])] - q;
    const Eigen::Vector3d b = vertices[std::size_t(f[1])] - q;
    const Eigen::Vector3d c = vertices[std::size_t(f[2])] - q;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(num, den);
  }
  return total / (4.0 * kPi);
}

const TriangleMesh& mesh_of(const Shape& s) {
  if (!s.mesh) throw Error("mesh shape has no triangle mesh attached");
  return *s.mesh;
}

/// Inclusive voxel index range [lo, hi] of the voxels whose cells meet a box given in grid units.
struct IndexRange {
  Eigen::Vector3i lo{0, 0, 0};
  Eigen::Vector3i hi{-1, -1, -1};
  bool empty() const { return (hi.array() < lo.array()).any(); }
  Eigen::Vector3i count() const { return (hi - lo).array() + 1; }
};

IndexRange index_range(const Eigen::Vector3d& gmin, const Eigen::Vector3d& gmax, const GridSpec& grid) {
  IndexRange r;
  for (int a = 0; a < 3; ++a) {
    const double lo = std::max(0.0, std::floor(gmin[a]));
    const double hi = std::min(double(grid.dims[a] - 1), std::floor(gmax[a]));
    if (!(lo <= hi)) return IndexRange{};
    r.lo[a] = int(lo);
    r.hi[a] = int(hi);
  }
  return r;
}

void voxelize_primitive(const ShapeInstance& inst, const GridSpec& grid, std::vector<std::uint8_t>& mask) {
  const Eigen::AlignedBox3d wb = inst.world_bounds();
  if (wb.isEmpty()) return;
  if (!wb.min().allFinite() || !wb.max().allFinite())
    throw Error(std::string(to_string(inst.shape.kind)) + " shape has a non-finite size or pose");
  const IndexRange r = index_range(grid.world_to_grid(wb.min()), grid.world_to_grid(wb.max()), grid);
  if (r.empty()) return;
  const Eigen::Isometry3d inv = inst.pose.inverse();
  for (int k = r.lo.z(); k <= r.hi.z(); ++k)
    for (int j = r.lo.y(); j <= r.hi.y(); ++j)
      for (int i = r.lo.x(); i <= r.hi.x(); ++i) {
        const Eigen::Vector3i ijk(i, j, k);
        if (inside_local(inst.shape, inv * grid.index_to_world(ijk))) mask[grid.linear(ijk)] = 1;
      }
}

/// Deterministic ray offset (in voxels) from the column centre: magnitude 1e-5 .. 1e-4, signs
/// alternating, u and v incommensurate so that no ray runs along a lattice diagonal.
double jitter(int axis, int ray, int component) {
  const double golden = 0.6180339887498949, plastic = 0.7548776662466927;
  const double seed = component == 0 ? 0.5 + (ray * 3 + axis) * golden : 0.25 + (ray * 3 + axis) * plastic;
  const double mag = 1e-5 * (1.0 + 9.0 * (seed - std::floor(seed)));
  const bool negative = component == 0 ? ((ray + axis) & 1) : (((ray + axis) >> 1) & 1);
  return negative ? -mag : mag;
}

struct Point2 {
  double u, v;
};

/// Twice the signed area of (a, b, p): > 0 when p is left of a -> b.
inline double orient(const Point2& a, const Point2& b, const Point2& p) {
  return (b.u - a.u) * (p.v - a.v) - (b.v - a.v) * (p.u - a.u);
}

/// Edge function of the directed edge a -> b at p, evaluated in a canonical vertex order so that
/// the opposite edge b -> a gives exactly the negated value.
inline double edge_function(const Point2& a, const Point2& b, const Point2& p) {
  const bool a_first = a.u < b.u || (a.u == b.u && a.v < b.v);
  return a_first ? orient(a, b, p) : -orient(b, a, p);
}

/// Top-left rule for points exactly on an edge: equivalent to nudging p by (-eps, -eps^2),
/// which assigns the point to exactly one of the two triangles sharing the edge.
inline bool edge_owns(const Point2& a, const Point2& b, double w) {
  if (w != 0.0) return w > 0.0;
  const double du = b.u - a.u, dv = b.v - a.v;
  return dv > 0.0 || (dv == 0.0 && du < 0.0);
}

struct Crossing {
  std::uint64_t ray;  // (column index) * rays_per_axis + ray number
  double t;           // crossing coordinate along the axis, in grid units
  bool operator<(const Crossing& o) const { return ray < o.ray || (ray == o.ray && t < o.t); }
};

void voxelize_mesh(const ShapeInstance& inst, const GridSpec& grid, const VoxelizeConfig& config,
                   std::vector<std::uint8_t>& mask) {
  const TriangleMesh& mesh = mesh_of(inst.shape);
  if (mesh.faces.empty()) return;

  // Mesh vertices in continuous grid coordinates (voxel centres at integer + 0.5).
  std::vector<Eigen::Vector3d> g(mesh.vertices.size());
  Eigen::Vector3d gmin = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d gmax = -gmin;
  for (std::size_t i = 0; i < g.size(); ++i) {
    g[i] = grid.world_to_grid(inst.pose * mesh.vertices[i]);
    if (!g[i].allFinite()) throw Error(format_error(mesh.source, "", "mesh vertex is not finite after placement"));
    gmin = gmin.cwiseMin(g[i]);
    gmax = gmax.cwiseMax(g[i]);
  }
  const IndexRange range = index_range(gmin, gmax, grid);
  if (range.empty()) return;
  const Eigen::Vector3i n = range.count();
  const std::size_t stride[3] = {1, std::size_t(n.x()), std::size_t(n.x()) * std::size_t(n.y())};
  const std::size_t cells = std::size_t(n.x()) * std::size_t(n.y()) * std::size_t(n.z());
  std::vector<std::uint8_t> votes(cells, 0);   // rays saying "inside"
  std::vector<std::uint8_t> broken(cells, 0);  // rays that abstain (odd number of crossings)

  const int rays = config.rays_per_axis;
  std::vector<Crossing> crossings;
  std::vector<double> du(static_cast<std::size_t>(rays)), dv(static_cast<std::size_t>(rays));
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    double du_min = 0.0, du_max = 0.0, dv_min = 0.0, dv_max = 0.0;
    for (int r = 0; r < rays; ++r) {
      du[std::size_t(r)] = jitter(a, r, 0);
      dv[std::size_t(r)] = jitter(a, r, 1);
      du_min = std::min(du_min, du[std::size_t(r)]);
      du_max = std::max(du_max, du[std::size_t(r)]);
      dv_min = std::min(dv_min, dv[std::size_t(r)]);
      dv_max = std::max(dv_max, dv[std::size_t(r)]);
    }
    crossings.clear();
    for (const Eigen::Vector3i& f : mesh.faces) {
      const Eigen::Vector3d& g0 = g[std::size_t(f[0])];
      const Eigen::Vector3d& g1 = g[std::size_t(f[1])];
      const Eigen::Vector3d& g2 = g[std::size_t(f[2])];
      Point2 p[3] = {{g0[u], g0[v]}, {g1[u], g1[v]}, {g2[u], g2[v]}};
      double depth[3] = {g0[a], g1[a], g2[a]};
      const double area2 = orient(p[0], p[1], p[2]);
      if (area2 == 0.0) continue;  // parallel to the ray: its edges belong to the neighbours
      if (area2 < 0.0) {
        std::swap(p[1], p[2]);
        std::swap(depth[1], depth[2]);
      }
      // Columns whose (jittered) ray positions can fall in the projected bounding box.
      const double umin = std::min({p[0].u, p[1].u, p[2].u}), umax = std::max({p[0].u, p[1].u, p[2].u});
      const double vmin = std::min({p[0].v, p[1].v, p[2].v}), vmax = std::max({p[0].v, p[1].v, p[2].v});
      const double cu0 = std::max(double(range.lo[u]), std::ceil(umin - 0.5 - du_max));
      const double cu1 = std::min(double(range.hi[u]), std::floor(umax - 0.5 - du_min));
      const double cv0 = std::max(double(range.lo[v]), std::ceil(vmin - 0.5 - dv_max));
      const double cv1 = std::min(double(range.hi[v]), std::floor(vmax - 0.5 - dv_min));
      if (!(cu0 <= cu1) || !(cv0 <= cv1)) continue;
      for (int cv = int(cv0); cv <= int(cv1); ++cv) {
        for (int cu = int(cu0); cu <= int(cu1); ++cu) {
          const std::uint64_t column =
              std::uint64_t(cu - range.lo[u]) + std::uint64_t(n[u]) * std::uint64_t(cv - range.lo[v]);
          for (int r = 0; r < rays; ++r) {
            const Point2 q{cu + 0.5 + du[std::size_t(r)], cv + 0.5 + dv[std::size_t(r)]};
            const double w0 = edge_function(p[1], p[2], q);
            if (!edge_owns(p[1], p[2], w0)) continue;
            const double w1 = edge_function(p[2], p[0], q);
            if (!edge_owns(p[2], p[0], w1)) continue;
            const double w2 = edge_function(p[0], p[1], q);
            if (!edge_owns(p[0], p[1], w2)) continue;
            const double sum = w0 + w1 + w2;
            const double t = sum > 0.0 ? (w0 * depth[0] + w1 * depth[1] + w2 * depth[2]) / sum
                                       : (depth[0] + depth[1] + depth[2]) / 3.0;
            crossings.push_back({column * std::uint64_t(rays) + std::uint64_t(r), t});
          }
        }
      }
    }
    std::sort(crossings.begin(), crossings.end());

    // Parity walk along each ray. Rays without crossings say "outside" everywhere; a ray with an
    // odd number of crossings cannot have met a closed surface (it went through a hole), so it
    // abstains on its whole column.
    for (std::size_t begin = 0; begin < crossings.size();) {
      std::size_t end = begin;
      while (end < crossings.size() && crossings[end].ray == crossings[begin].ray) ++end;
      const std::uint64_t column = crossings[begin].ray / std::uint64_t(rays);
      const std::size_t ju = std::size_t(column % std::uint64_t(n[u]));
      const std::size_t jv = std::size_t(column / std::uint64_t(n[u]));
      const std::size_t base = ju * stride[u] + jv * stride[v];
      if ((end - begin) & 1) {
        for (int ia = 0; ia < n[a]; ++ia) ++broken[base + std::size_t(ia) * stride[a]];
        begin = end;
        continue;
      }
      std::size_t next = begin;
      for (int ia = 0; ia < n[a]; ++ia) {
        const double centre = range.lo[a] + ia + 0.5;
        while (next < end && crossings[next].t < centre) ++next;
        if (next == end) break;  // past the last crossing: outside from here on
        if ((next - begin) & 1) ++votes[base + std::size_t(ia) * stride[a]];
      }
      begin = end;
    }
  }

  // Strict majority of the rays that voted. A tie (or no valid ray at all, which needs holes on
  // every axis through the voxel) is settled by the winding number, which is invariant under the
  // world -> grid similarity transform and so is evaluated on the grid-space vertices. That costs
  // O(triangles) per voxel; for badly open meshes (a lone sheet leaves nearly every voxel
  // undecided) the work is capped and undecided voxels then stay outside.
  const int total = 3 * rays;
  std::vector<std::size_t> undecided;
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i) {
        const std::size_t local = std::size_t(i) * stride[0] + std::size_t(j) * stride[1] + std::size_t(k) * stride[2];
        const int valid = total - int(broken[local]);
        const int in = 2 * int(votes[local]);
        if (in > valid)
          mask[grid.linear(range.lo + Eigen::Vector3i(i, j, k))] = 1;
        else if (in == valid)
          undecided.push_back(local);
      }
  if (double(undecided.size()) * double(mesh.faces.size()) > kWindingBudget) return;
  for (const std::size_t local : undecided) {
    const Eigen::Vector3i ijk =
        range.lo +
        Eigen::Vector3i(int(local % stride[1]), int((local / stride[1]) % std::size_t(n.y())), int(local / stride[2]));
    if (std::abs(winding_number(g, mesh.faces, ijk.cast<double>() + Eigen::Vector3d::Constant(0.5))) >= 0.5)
      mask[grid.linear(ijk)] = 1;
  }
}

}  // namespace

std::vector<std::uint8_t> voxelize_solid(const ShapeInstance& shape, const GridSpec& grid,
                                         const VoxelizeConfig& config) {
  if (config.rays_per_axis < 1 || config.rays_per_axis > kMaxRaysPerAxis) {
    std::ostringstream msg;
    msg << "must be between 1 and " << kMaxRaysPerAxis << " (got " << config.rays_per_axis << ")";
    throw Error(format_error("", "rays_per_axis", msg.str()));
  }
  if (!(grid.resolution > 0.0) || !std::isfinite(grid.resolution) || !grid.origin.allFinite()) {
    std::ostringstream msg;
    msg << "grid resolution must be positive and finite and the origin finite (resolution " << grid.resolution << ")";
    throw Error(msg.str());
  }
  if ((grid.dims.array() < 0).any()) throw Error("grid dims must not be negative");
  std::vector<std::uint8_t> mask(grid.size(), 0);
  if (mask.empty()) return mask;
  if (shape.shape.kind == Shape::Kind::Mesh)
    voxelize_mesh(shape, grid, config, mask);
  else
    voxelize_primitive(shape, grid, mask);
  return mask;
}

bool point_inside(const ShapeInstance& shape, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = shape.pose.inverse() * p;
  if (shape.shape.kind != Shape::Kind::Mesh) return inside_local(shape.shape, q);
  const TriangleMesh& mesh = mesh_of(shape.shape);
  const Eigen::AlignedBox3d b = mesh.bounds();
  if (b.isEmpty() || !b.contains(q)) return false;  // the winding number is ~0 outside the bounds
  return std::abs(winding_number(mesh.vertices, mesh.faces, q)) >= 0.5;
}

BodyPoints voxelize_body(const Shape& shape, double resolution) {
  const std::string file = shape.kind == Shape::Kind::Mesh ? mesh_of(shape).source : std::string();
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    std::ostringstream msg;
    msg << "voxel resolution must be positive and finite (got " << resolution << ")";
    throw Error(format_error(file, "", msg.str()));
  }
  std::ostringstream empty_msg;
  empty_msg << to_string(shape.kind) << " shape has no voxel centre inside at resolution " << resolution;

  const Eigen::AlignedBox3d b = shape.local_bounds();
  if (b.isEmpty()) throw Error(format_error(file, "", empty_msg.str()));
  if (!b.min().allFinite() || !b.max().allFinite())
    throw Error(format_error(file, "", std::string(to_string(shape.kind)) + " shape has a non-finite size"));

  // Lattice cells k = lo .. hi-1 (one spare layer each side); cell k spans [k, k+1) * resolution.
  Eigen::Vector3i lo, dims;
  double cells = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double l = std::floor(b.min()[a] / resolution) - 1.0;
    const double h = std::ceil(b.max()[a] / resolution) + 1.0;
    cells *= h - l;
    if (!(std::abs(l) < 1e9 && std::abs(h) < 1e9) || cells > 4e8) {
      std::ostringstream msg;
      msg << to_string(shape.kind) << " shape is too large to voxelize at resolution " << resolution;
      throw Error(format_error(file, "", msg.str()));
    }
    lo[a] = int(l);
    dims[a] = int(h - l);
  }
  GridSpec spec;
  spec.origin = lo.cast<double>() * resolution;
  spec.resolution = resolution;
  spec.dims = dims;

  const std::vector<std::uint8_t> mask = voxelize_solid(ShapeInstance{shape, Eigen::Isometry3d::Identity()}, spec);
  BodyPoints out;
  for (std::size_t idx = 0; idx < mask.size(); ++idx) {
    if (!mask[idx]) continue;
    const Eigen::Vector3i k = lo + spec.unlinear(idx);
    out.lattice.push_back(k);
    out.points.push_back((k.cast<double>() + Eigen::Vector3d::Constant(0.5)) * resolution);
  }
  if (out.points.empty()) throw Error(format_error(file, "", empty_msg.str()));
  return out;
}

}  // namespace pliant::core
