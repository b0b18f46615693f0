// sdf.cpp — signed distance fields: the Felzenszwalb–Huttenlocher squared EDT, the SDF builder with
// exact FCL near-surface refinement, and trilinear interpolation / gradient of the sampled field.
// Conventions (sign, half-voxel offset, union rules) are documented in sdf.h.
#include "pliant/core/sdf.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <thread>

#include "pliant/core/error.h"
#include "pliant/core/voxelize.h"

namespace pliant::core {
namespace {

constexpr double kInfD = std::numeric_limits<double>::infinity();
constexpr float kInfF = std::numeric_limits<float>::infinity();

std::string to_text(const Eigen::Vector3i& v) {
  std::ostringstream os;
  os << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return os.str();
}

std::string to_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

[[noreturn]] void fail(const std::string& field, const std::string& message) {
  throw Error(format_error("", field, message));
}

void check_spec(const GridSpec& spec, const std::string& field) {
  if (!(std::isfinite(spec.resolution) && spec.resolution > 0.0)) {
    fail(field + ".resolution", "must be positive and finite, got " + to_text(spec.resolution));
  }
  if (spec.dims.minCoeff() < 1) fail(field + ".dims", "every dimension must be >= 1, got " + to_text(spec.dims));
  if (!spec.origin.allFinite()) fail(field + ".origin", "must be finite");
}

/// Runs fn(begin, end) on blocks of [0, n) on up to hardware_concurrency() threads (dynamic scheduling).
/// fn must only write state owned by its block, so the outcome does not depend on the schedule.
template <class Fn>
void parallel_blocks(std::size_t n, std::size_t block, std::size_t min_parallel, Fn&& fn) {
  if (n == 0) return;
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t workers = n < min_parallel ? 1 : std::min(hw, (n + block - 1) / block);
  if (workers <= 1) {
    fn(std::size_t(0), n);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(workers);
  auto work = [&](std::size_t w) {
    try {
      for (;;) {
        const std::size_t b = next.fetch_add(block);
        if (b >= n) break;
        fn(b, std::min(n, b + block));
      }
    } catch (...) {
      errors[w] = std::current_exception();
      next.store(n);
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

/// 1-D squared distance transform (Felzenszwalb & Huttenlocher 2012, Alg. 1): d[q] = min_p (q-p)^2 + f[p]
/// over the finite samples p of f; all-infinite input gives all-infinite output. v needs n ints, z n+1.
void edt_1d(const double* f, int n, double* d, int* v, double* z) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (std::isinf(f[q])) continue;
    const double fq = f[q] + double(q) * double(q);
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInfD;
      z[1] = kInfD;
      continue;
    }
    double s = 0.0;
    for (;;) {  // z[0] = -inf ends the loop at k == 0 at the latest
      const int p = v[k];
      s = (fq - (f[p] + double(p) * double(p))) / (2.0 * double(q - p));
      if (s <= z[k]) {
        --k;
      } else {
        break;
      }
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInfD;
  }
  if (k < 0) {
    std::fill(d, d + n, kInfD);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < double(q)) ++k;
    const double dq = double(q - v[k]);
    d[q] = dq * dq + f[v[k]];
  }
}

/// First EDT pass, along x, straight from the mask: squared distance to the nearest target voxel of the
/// same row (two sweeps), infinite for rows without one.
void edt_rows(const std::vector<std::uint8_t>& mask, const Eigen::Vector3i& dims, std::uint8_t target,
              std::vector<float>& out) {
  const int nx = dims.x();
  const std::size_t rows = mask.size() / std::size_t(nx);
  parallel_blocks(rows, 512, 4096, [&](std::size_t begin, std::size_t end) {
    for (std::size_t r = begin; r < end; ++r) {
      const std::uint8_t* m = mask.data() + r * std::size_t(nx);
      float* o = out.data() + r * std::size_t(nx);
      int last = -1;  // nearest target at or left of x
      for (int x = 0; x < nx; ++x) {
        if (m[x] == target) last = x;
        o[x] = last < 0 ? kInfF : float(x - last);
      }
      last = -1;  // nearest target at or right of x
      for (int x = nx - 1; x >= 0; --x) {
        if (m[x] == target) last = x;
        const float right = last < 0 ? kInfF : float(last - x);
        const float d = std::min(o[x], right);
        o[x] = d * d;
      }
    }
  });
}

/// One separable EDT pass along `axis` (FH parabolas; used for y and z), in place on `data`.
void edt_pass(std::vector<float>& data, const Eigen::Vector3i& dims, int axis) {
  const std::size_t nx = std::size_t(dims.x()), ny = std::size_t(dims.y());
  const int n = dims[axis];
  const std::size_t stride = axis == 0 ? 1 : axis == 1 ? nx : nx * ny;
  const std::size_t lines = data.size() / std::size_t(n);
  auto line_base = [&](std::size_t l) -> std::size_t {
    if (axis == 0) return l * nx;                         // l = y + ny*z
    if (axis == 1) return (l % nx) + nx * ny * (l / nx);  // l = x + nx*z
    return l;                                             // l = x + nx*y
  };
  parallel_blocks(lines, 256, 4096, [&](std::size_t begin, std::size_t end) {
    const std::size_t len = std::size_t(n);
    std::vector<double> f(len), d(len), z(len + 1);
    std::vector<int> v(len);
    for (std::size_t l = begin; l < end; ++l) {
      const std::size_t base = line_base(l);
      for (int q = 0; q < n; ++q) f[std::size_t(q)] = double(data[base + std::size_t(q) * stride]);
      edt_1d(f.data(), n, d.data(), v.data(), z.data());
      for (int q = 0; q < n; ++q) data[base + std::size_t(q) * stride] = float(d[std::size_t(q)]);
    }
  });
}

/// Closed-form distance from a point inside a primitive (shape frame) to its surface; <= 0 outside.
double primitive_depth(const Shape& s, const Eigen::Vector3d& q) {
  switch (s.kind) {
    case Shape::Kind::Box: {
      const Eigen::Vector3d h = 0.5 * s.size;
      return (h - q.cwiseAbs()).minCoeff();
    }
    case Shape::Kind::Sphere:
      return s.radius - q.norm();
    case Shape::Kind::Cylinder:
      return std::min(s.radius - std::hypot(q.x(), q.y()), 0.5 * s.height - std::abs(q.z()));
    case Shape::Kind::Mesh:
      break;
  }
  return 0.0;
}

/// A shape prepared for exact distance queries.
struct ExactShape {
  const ShapeInstance* instance = nullptr;
  std::shared_ptr<fcl::CollisionGeometryd> geometry;  ///< primitive, or BVHModel<OBBRSS> in the shape frame
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d inv_pose = Eigen::Isometry3d::Identity();
  Eigen::AlignedBox3d reach;  ///< world AABB grown by the refinement margin
  bool is_mesh = false;
};

ExactShape make_exact_shape(const ShapeInstance& inst, std::size_t index, double margin) {
  const std::string field = "shapes[" + std::to_string(index) + "]";
  const Shape& s = inst.shape;
  ExactShape e;
  e.instance = &inst;
  e.pose = inst.pose;
  e.inv_pose = inst.pose.inverse();
  if (!inst.pose.matrix().allFinite()) fail(field + ".pose", "must be finite");
  switch (s.kind) {
    case Shape::Kind::Box:
      if (!(s.size.minCoeff() > 0.0) || !s.size.allFinite()) {
        fail(field + ".size", "box edge lengths must be positive, got [" + to_text(s.size.x()) + ", " +
                                  to_text(s.size.y()) + ", " + to_text(s.size.z()) + "]");
      }
      e.geometry = std::make_shared<fcl::Boxd>(s.size);
      break;
    case Shape::Kind::Sphere:
      if (!(s.radius > 0.0) || !std::isfinite(s.radius)) {
        fail(field + ".radius", "sphere radius must be positive, got " + to_text(s.radius));
      }
      e.geometry = std::make_shared<fcl::Sphered>(s.radius);
      break;
    case Shape::Kind::Cylinder:
      if (!(s.radius > 0.0) || !std::isfinite(s.radius)) {
        fail(field + ".radius", "cylinder radius must be positive, got " + to_text(s.radius));
      }
      if (!(s.height > 0.0) || !std::isfinite(s.height)) {
        fail(field + ".height", "cylinder height must be positive, got " + to_text(s.height));
      }
      e.geometry = std::make_shared<fcl::Cylinderd>(s.radius, s.height);
      break;
    case Shape::Kind::Mesh: {
      if (!s.mesh || s.mesh->faces.empty()) fail(field + ".mesh", "mesh is missing or has no faces");
      const TriangleMesh& m = *s.mesh;
      const int nv = int(m.vertices.size());
      std::vector<fcl::Triangle> tris;
      tris.reserve(m.faces.size());
      for (std::size_t f = 0; f < m.faces.size(); ++f) {
        const Eigen::Vector3i& t = m.faces[f];
        if (t.minCoeff() < 0 || t.maxCoeff() >= nv) {
          fail(field + ".mesh.faces[" + std::to_string(f) + "]",
               "vertex index out of range " + to_text(t) + " (" + std::to_string(nv) + " vertices" +
                   (m.source.empty() ? std::string() : ", " + m.source) + ")");
        }
        tris.emplace_back(std::size_t(t.x()), std::size_t(t.y()), std::size_t(t.z()));
      }
      for (const auto& v : m.vertices) {
        if (!v.allFinite()) fail(field + ".mesh.vertices", "non-finite vertex");
      }
      auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
      bvh->beginModel(int(tris.size()), nv);
      bvh->addSubModel(m.vertices, tris);
      bvh->endModel();
      e.geometry = bvh;
      e.is_mesh = true;
      break;
    }
  }
  e.geometry->computeLocalAABB();
  const fcl::AABBd& box = e.geometry->aabb_local;
  Eigen::AlignedBox3d world;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? box.max_.x() : box.min_.x(), (c & 2) ? box.max_.y() : box.min_.y(),
                                 (c & 4) ? box.max_.z() : box.min_.z());
    world.extend(inst.pose * corner);
  }
  e.reach = Eigen::AlignedBox3d(world.min() - Eigen::Vector3d::Constant(margin),
                                world.max() + Eigen::Vector3d::Constant(margin));
  return e;
}

/// Per-thread query state: a radius-0 FCL sphere used as the query point.
class Prober {
 public:
  explicit Prober(double res)
      : nudge_(Eigen::Vector3d(0.5377, 0.8314, 0.1385).normalized() * (1e-8 * res)), resolution_(res) {}

  /// Unsigned distance from world point p to a primitive's surface; `inside` tells whether p is in it.
  double primitive(const ExactShape& s, const Eigen::Vector3d& p, bool& inside) const {
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = p;
    fcl::DistanceRequestd request;  // unsigned, GST_LIBCCD: closed-form sphere-primitive solvers
    fcl::DistanceResultd result;
    fcl::distance(&point_, tf, s.geometry.get(), s.pose, request, result);
    if (result.min_distance >= 0.0) {
      inside = false;
      return result.min_distance;
    }
    // FCL reports -1 for touching/penetrating; the depth inside a convex primitive is a closed form.
    inside = true;
    return std::max(0.0, primitive_depth(s.instance->shape, s.inv_pose * p));
  }

  /// Unsigned distance from world point p to a mesh's surface (FCL BVH; valid from inside as well).
  double mesh(const ExactShape& s, const Eigen::Vector3d& p) const {
    const Eigen::Vector3d local = s.inv_pose * p;
    double d = 0.0;
    if (mesh_query(s, local + nudge_, d)) return d;
    if (mesh_query(s, local - nudge_, d)) return d;
    return 0.0;  // both probes touch a triangle: p is within |nudge_| of the surface
  }

 private:
  fcl::Sphered point_{0.0};
  Eigen::Vector3d nudge_;  ///< tiny fixed offset that keeps mesh queries off exactly-touching configurations
  double resolution_;

  /// One BVH query in the mesh frame. False when FCL's answer is not self-consistent (it leaves the
  /// distance uninitialised when the query sphere touches a triangle).
  bool mesh_query(const ExactShape& s, const Eigen::Vector3d& local, double& d) const {
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = local;
    fcl::DistanceRequestd request(true);  // nearest points, for the consistency check
    fcl::DistanceResultd result;
    fcl::distance(s.geometry.get(), fcl::Transform3d::Identity(), &point_, tf, request, result);
    d = result.min_distance;
    if (!std::isfinite(d) || d < 0.0) return false;
    const Eigen::Vector3d& on_mesh = result.nearest_points[0];  // mesh frame (identity pose)
    return on_mesh.allFinite() && std::abs((local - on_mesh).norm() - d) <= 1e-6 * resolution_;
  }
};

/// Replaces the magnitude of band voxels by exact distances to `shapes` (rules in sdf.h).
void refine_band(const GridSpec& spec, const std::vector<std::uint8_t>& inside,
                 const std::vector<ShapeInstance>& shapes, const SdfConfig& config, std::vector<float>& values) {
  const double res = spec.resolution;
  const double margin = (config.exact_band + 1.0) * res;  // band + the EDT's half-voxel offset, rounded up
  std::vector<ExactShape> exact;
  exact.reserve(shapes.size());
  for (std::size_t i = 0; i < shapes.size(); ++i) exact.push_back(make_exact_shape(shapes[i], i, margin));

  const double band = config.exact_band * res;
  std::vector<std::size_t> voxels;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::abs(values[i]) <= band) voxels.push_back(i);
  }

  parallel_blocks(voxels.size(), 128, 256, [&](std::size_t begin, std::size_t end) {
    const Prober prober(res);
    std::vector<const ExactShape*> near;
    near.reserve(exact.size());
    for (std::size_t b = begin; b < end; ++b) {
      const std::size_t idx = voxels[b];
      const Eigen::Vector3d p = spec.index_to_world(spec.unlinear(idx));
      near.clear();
      for (const auto& s : exact) {
        if (s.reach.contains(p)) near.push_back(&s);
      }
      if (near.empty()) continue;
      const bool in = inside[idx] != 0;
      double deepest = -1.0;   // max surface distance over the shapes containing p
      double nearest = kInfD;  // min surface distance over all shapes
      // Primitives first: their containment is exact and may make a mesh's inside test unnecessary.
      for (const ExactShape* s : near) {
        if (s->is_mesh) continue;
        bool contains = false;
        const double u = prober.primitive(*s, p, contains);
        nearest = std::min(nearest, u);
        if (contains) deepest = std::max(deepest, u);
      }
      for (const ExactShape* s : near) {
        if (!s->is_mesh) continue;
        const double u = prober.mesh(*s, p);
        nearest = std::min(nearest, u);
        if (!in || u <= deepest) continue;  // containment cannot change the result
        const bool contains = near.size() == 1 ? true : point_inside(*s->instance, p);
        if (contains) deepest = u;
      }
      const double magnitude = (in && deepest >= 0.0) ? deepest : nearest;
      values[idx] = float(in ? -magnitude : magnitude);
    }
  });
}

}  // namespace

SignedDistanceField::SignedDistanceField(const GridSpec& spec, std::vector<float> values)
    : spec_(spec), values_(std::move(values)) {
  check_spec(spec_, "sdf.spec");
  if (values_.size() != spec_.size()) {
    fail("sdf.values", "expected " + std::to_string(spec_.size()) + " values for dims " + to_text(spec_.dims) +
                           ", got " + std::to_string(values_.size()));
  }
}

double SignedDistanceField::distance(const Eigen::Vector3d& p) const {
  if (values_.empty()) fail("sdf", "distance() called on an empty field");
  if (!p.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d g = spec_.world_to_grid(p) - Eigen::Vector3d::Constant(0.5);
  std::size_t i0[3], i1[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    const int n = spec_.dims[a];
    const double x = std::clamp(g[a], 0.0, double(n - 1));
    const int i = n >= 2 ? std::min(int(x), n - 2) : 0;
    i0[a] = std::size_t(i);
    i1[a] = std::size_t(std::min(i + 1, n - 1));
    t[a] = n >= 2 ? x - double(i) : 0.0;
  }
  const std::size_t nx = std::size_t(spec_.dims.x()), nxy = nx * std::size_t(spec_.dims.y());
  auto v = [&](std::size_t x, std::size_t y, std::size_t z) { return double(values_[x + nx * y + nxy * z]); };
  const double c00 = v(i0[0], i0[1], i0[2]) + t[0] * (v(i1[0], i0[1], i0[2]) - v(i0[0], i0[1], i0[2]));
  const double c10 = v(i0[0], i1[1], i0[2]) + t[0] * (v(i1[0], i1[1], i0[2]) - v(i0[0], i1[1], i0[2]));
  const double c01 = v(i0[0], i0[1], i1[2]) + t[0] * (v(i1[0], i0[1], i1[2]) - v(i0[0], i0[1], i1[2]));
  const double c11 = v(i0[0], i1[1], i1[2]) + t[0] * (v(i1[0], i1[1], i1[2]) - v(i0[0], i1[1], i1[2]));
  const double c0 = c00 + t[1] * (c10 - c00);
  const double c1 = c01 + t[1] * (c11 - c01);
  return c0 + t[2] * (c1 - c0);
}

Eigen::Vector3d SignedDistanceField::gradient(const Eigen::Vector3d& p) const {
  if (values_.empty()) fail("sdf", "gradient() called on an empty field");
  if (!p.allFinite()) return Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  const double res = spec_.resolution;
  const double h = 0.5 * res;
  Eigen::Vector3d grad = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a) {
    const int n = spec_.dims[a];
    if (n < 2) continue;  // the field is constant along a one-voxel axis
    const double lo = spec_.origin[a] + 0.5 * res;
    const double hi = spec_.origin[a] + (double(n) - 0.5) * res;
    const double x = std::clamp(p[a], lo, hi);
    const double x0 = std::max(x - h, lo);  // one-sided at the voxel-centre box's faces
    const double x1 = std::min(x + h, hi);
    Eigen::Vector3d q0 = p, q1 = p;
    q0[a] = x0;
    q1[a] = x1;
    grad[a] = (distance(q1) - distance(q0)) / (x1 - x0);
  }
  return grad;
}

std::vector<float> distance_transform_sq(const std::vector<std::uint8_t>& mask, const Eigen::Vector3i& dims,
                                         std::uint8_t target) {
  if (dims.minCoeff() < 0) fail("distance_transform.dims", "dimensions must be >= 0, got " + to_text(dims));
  const std::size_t n = std::size_t(dims.x()) * std::size_t(dims.y()) * std::size_t(dims.z());
  if (mask.size() != n) {
    fail("distance_transform.mask", "expected " + std::to_string(n) + " values for dims " + to_text(dims) + ", got " +
                                        std::to_string(mask.size()));
  }
  std::vector<float> out(n);
  if (n == 0) return out;
  edt_rows(mask, dims, target, out);
  for (int axis = 1; axis < 3; ++axis) {
    if (dims[axis] > 1) edt_pass(out, dims, axis);  // a one-voxel axis leaves the values unchanged
  }
  return out;
}

SignedDistanceField build_sdf(const GridSpec& spec, const std::vector<std::uint8_t>& occupancy,
                              const std::vector<ShapeInstance>& shapes, const SdfConfig& config) {
  check_spec(spec, "sdf.spec");
  if (occupancy.size() != spec.size()) {
    fail("sdf.occupancy", "expected " + std::to_string(spec.size()) + " voxels for dims " + to_text(spec.dims) +
                              ", got " + std::to_string(occupancy.size()));
  }
  if (!(std::isfinite(config.exact_band) && config.exact_band >= 0.0)) {
    fail("sdf.exact_band", "must be finite and >= 0, got " + to_text(config.exact_band));
  }
  if (!(config.max_distance > 0.0f)) {
    fail("sdf.max_distance", "must be > 0, got " + to_text(double(config.max_distance)));
  }
  const std::size_t n = spec.size();
  const bool binary = std::all_of(occupancy.begin(), occupancy.end(), [](std::uint8_t v) { return v <= 1; });
  std::vector<std::uint8_t> normalized;
  if (!binary) {
    normalized.resize(n);
    for (std::size_t i = 0; i < n; ++i) normalized[i] = occupancy[i] != 0 ? 1 : 0;
  }
  const std::vector<std::uint8_t>& inside = binary ? occupancy : normalized;
  std::vector<float> values = distance_transform_sq(inside, spec.dims, 1);  // becomes the field in place
  // Depth inside: the space beyond the grid counts as outside (along every axis with more than one
  // voxel; a one-voxel axis is a 2-D slice, treated as an infinite extrusion). A solid cut by or
  // touching the grid boundary thus gets small depths there, its boundary voxels fall into the exact
  // FCL band, and the refinement measures the distance to the solid's real surface.
  std::vector<float> to_outside(n);
  {
    Eigen::Vector3i pad;
    for (int a = 0; a < 3; ++a) pad[a] = spec.dims[a] > 1 ? 1 : 0;
    const Eigen::Vector3i pd = spec.dims + 2 * pad;
    std::vector<std::uint8_t> padded(std::size_t(pd.x()) * std::size_t(pd.y()) * std::size_t(pd.z()), 0);
    const auto pidx = [&](int i, int j, int k) {
      return std::size_t(i + pad.x()) +
             std::size_t(pd.x()) * (std::size_t(j + pad.y()) + std::size_t(pd.y()) * std::size_t(k + pad.z()));
    };
    for (int k = 0; k < spec.dims.z(); ++k)
      for (int j = 0; j < spec.dims.y(); ++j)
        for (int i = 0; i < spec.dims.x(); ++i) padded[pidx(i, j, k)] = inside[spec.linear({i, j, k})];
    const std::vector<float> d = distance_transform_sq(padded, pd, 0);
    for (int k = 0; k < spec.dims.z(); ++k)
      for (int j = 0; j < spec.dims.y(); ++j)
        for (int i = 0; i < spec.dims.x(); ++i) to_outside[spec.linear({i, j, k})] = d[pidx(i, j, k)];
  }

  const double res = spec.resolution;
  parallel_blocks(n, 1 << 16, 1 << 17, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      values[i] = inside[i] ? float(-res * (std::sqrt(double(to_outside[i])) - 0.5))
                            : float(res * (std::sqrt(double(values[i])) - 0.5));
    }
  });

  if (config.use_fcl && !shapes.empty()) refine_band(spec, inside, shapes, config, values);

  const float cap = config.max_distance;
  for (float& v : values) v = std::clamp(v, -cap, cap);
  return SignedDistanceField(spec, std::move(values));
}

SignedDistanceField build_sdf_for_shapes(const GridSpec& spec, const std::vector<ShapeInstance>& shapes,
                                         const SdfConfig& config) {
  check_spec(spec, "sdf.spec");
  std::vector<std::uint8_t> occupancy(spec.size(), 0);
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const std::vector<std::uint8_t> mask = voxelize_solid(shapes[s], spec);
    if (mask.size() != occupancy.size()) {
      fail("shapes[" + std::to_string(s) + "]", "voxelization returned " + std::to_string(mask.size()) +
                                                    " voxels, expected " + std::to_string(occupancy.size()));
    }
    for (std::size_t i = 0; i < occupancy.size(); ++i) occupancy[i] |= mask[i] ? 1 : 0;
  }
  return build_sdf(spec, occupancy, shapes, config);
}

}  // namespace pliant::core
