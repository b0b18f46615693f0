// astar.cpp — Algorithm 1 (p-weighted A*) on flat per-voxel arrays with a binary heap.
#include "pliant/planners/astar.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <thread>

#include "pliant/core/error.h"

namespace pliant::planners {

using namespace pliant::core;

LatticeCosts::LatticeCosts(const World& world, const Pose& start) : world_(&world), start_(start) {
  lattice_ = world.grid->spec();
  start_node_ = lattice_.world_to_index(start.position);
  cost_.assign(lattice_.size(), 0.0f);
  known_.assign(lattice_.size(), 0);
}

Pose LatticeCosts::pose(const Eigen::Vector3i& ijk) const {
  Pose p = start_;
  p.position = start_.position + (ijk - start_node_).cast<double>() * lattice_.resolution;
  return p;
}

float LatticeCosts::cost(std::size_t node, std::size_t* evaluated) {
  if (!known_[node]) {
    cost_[node] = float(world_->cost.evaluate(pose(lattice_.unlinear(node)).isometry()));
    known_[node] = 1;
    if (evaluated) ++*evaluated;
  }
  return cost_[node];
}

void LatticeCosts::fill_all(unsigned threads) {
  if (complete_) return;
  threads = std::max(1u, threads);
  std::atomic<std::size_t> next{0};
  const std::size_t n = lattice_.size(), chunk = 4096;
  auto work = [&] {
    for (;;) {
      const std::size_t b = next.fetch_add(chunk);
      if (b >= n) return;
      for (std::size_t i = b; i < std::min(n, b + chunk); ++i) {
        cost_[i] = float(world_->cost.evaluate(pose(lattice_.unlinear(i)).isometry()));
        known_[i] = 1;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  complete_ = true;
}

AStarPlanner::AStarPlanner() : Planner("astar") {
  params_.declare_double("p", &p_, 0.5, 0.0, 1.0,
                         "weight of deformation vs length: f = (1-p)(g+h) + p*deform (Algorithm 1)");
  params_.declare_int("connectivity", &connectivity_, 26, 6, 26, "lattice neighbours: 6 or 26");
  params_.declare_int("swept_moves", &swept_moves_, 1, 0, 1,
                      "1: a diagonal move needs every state it sweeps past to be feasible and no costlier than its "
                      "end (no corner cutting); 0: plain lattice moves");
  params_.declare_int("max_expansions", &max_expansions_, 0, 0, 1LL << 40,
                      "stop after this many expansions; 0 = no limit");
}

namespace {

struct HeapItem {
  double f;
  double g;
  std::uint32_t node;
};
struct HeapOrder {
  // min-heap on f; ties: larger g first (deeper), then lower node index (determinism)
  bool operator()(const HeapItem& a, const HeapItem& b) const {
    if (a.f != b.f) return a.f > b.f;
    if (a.g != b.g) return a.g < b.g;
    return a.node > b.node;
  }
};

}  // namespace

PlanResult AStarPlanner::solve(const PlanRequest& req) {
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult res;
  const World& w = *req.world;
  if (connectivity_ != 6 && connectivity_ != 26)
    throw Error(format_error("astar", "connectivity", "must be 6 or 26, got " + std::to_string(connectivity_)));
  std::shared_ptr<LatticeCosts> costs = shared_ ? shared_ : std::make_shared<LatticeCosts>(w, req.start);
  const GridSpec& L = costs->lattice();
  const std::size_t n = L.size();
  std::size_t evaluated = 0, expansions = 0;
  const auto finish = [&](PlanStatus s, std::string msg) {
    res.status = s;
    res.message = std::move(msg);
    res.stats["expansions"] = double(expansions);
    res.stats["states_evaluated"] = double(evaluated);
    res.plan_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
  };
  const Eigen::Vector3i s0 = costs->start_node();
  const Eigen::Vector3d goal_off = (req.goal.position - req.start.position) / L.resolution;
  const Eigen::Vector3i gi = s0 + Eigen::Vector3i(int(std::lround(goal_off.x())), int(std::lround(goal_off.y())),
                                                  int(std::lround(goal_off.z())));
  if (!L.contains_index(s0)) return finish(PlanStatus::InvalidStart, "start is outside the grid");
  if (!L.contains_index(gi)) return finish(PlanStatus::InvalidGoal, "goal is outside the grid");
  const std::size_t start = L.linear(s0), goal = L.linear(gi);
  const float c_start = costs->cost(start, &evaluated);
  if (!cost_feasible(c_start)) return finish(PlanStatus::InvalidStart, "start state is infeasible");
  const float c_goal = costs->cost(goal, &evaluated);
  if (!cost_feasible(c_goal)) return finish(PlanStatus::InvalidGoal, "goal state is infeasible");
  const bool snapped = (goal_off - (gi - s0).cast<double>()).norm() > 1e-6;

  // neighbour offsets and step lengths (in voxels)
  struct Nb {
    int dx, dy, dz;
    double len;
    std::vector<Eigen::Vector3i> swept;  ///< the other corners of the move's unit box
  };
  std::vector<Nb> nbs;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int m = std::abs(dx) + std::abs(dy) + std::abs(dz);
        if (m == 0 || (connectivity_ == 6 && m != 1)) continue;
        Nb nb{dx, dy, dz, std::sqrt(double(m)), {}};
        if (swept_moves_ && m > 1)
          for (int c = 1; c < 7; ++c) {
            const Eigen::Vector3i k((c & 1) * dx, ((c >> 1) & 1) * dy, ((c >> 2) & 1) * dz);
            if (k != Eigen::Vector3i(dx, dy, dz) && k != Eigen::Vector3i::Zero() &&
                std::find(nb.swept.begin(), nb.swept.end(), k) == nb.swept.end())
              nb.swept.push_back(k);
          }
        nbs.push_back(nb);
      }

  const double p = p_, q = 1.0 - p_;
  std::vector<double> gval(n, std::numeric_limits<double>::infinity());
  std::vector<double> glen(n, 0.0), gdef(n, 0.0);
  std::vector<std::uint32_t> parent(n, std::numeric_limits<std::uint32_t>::max());
  std::vector<std::uint8_t> closed(n, 0);
  const auto h = [&](const Eigen::Vector3i& ijk) { return q * (ijk - gi).cast<double>().norm(); };
  std::priority_queue<HeapItem, std::vector<HeapItem>, HeapOrder> open;
  gval[start] = p * double(c_start);
  gdef[start] = double(c_start);
  open.push({gval[start] + h(s0), gval[start], std::uint32_t(start)});
  bool found = false;
  while (!open.empty()) {
    const HeapItem top = open.top();
    open.pop();
    const std::size_t u = top.node;
    if (closed[u] || top.g > gval[u]) continue;
    closed[u] = 1;
    ++expansions;
    if (u == goal) {
      found = true;
      break;
    }
    if (max_expansions_ > 0 && (long long)expansions >= max_expansions_)
      return finish(PlanStatus::IterationLimit, "expansion limit reached");
    if ((expansions & 1023) == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > req.time_limit)
      return finish(PlanStatus::Timeout, "time limit reached");
    const Eigen::Vector3i ui = L.unlinear(u);
    for (const Nb& nb : nbs) {
      const Eigen::Vector3i vi(ui.x() + nb.dx, ui.y() + nb.dy, ui.z() + nb.dz);
      if (!L.contains_index(vi)) continue;
      const std::size_t v = L.linear(vi);
      if (closed[v]) continue;
      const float c = costs->cost(v, &evaluated);
      if (!cost_feasible(c)) continue;  // NaN / forbidden states are pruned
      bool sweep_ok = true;
      for (const Eigen::Vector3i& k : nb.swept) {
        const Eigen::Vector3i wi = ui + k;
        const float cw = L.contains_index(wi) ? costs->cost(L.linear(wi), &evaluated) : c;
        if (!cost_feasible(cw) || cw > c + 1e-5f * std::max(1.0f, c)) {  // ties within float rounding pass
          sweep_ok = false;
          break;
        }
      }
      if (!sweep_ok) continue;
      const double g = gval[u] + q * nb.len + p * double(c);
      if (g < gval[v]) {
        gval[v] = g;
        glen[v] = glen[u] + nb.len;
        gdef[v] = gdef[u] + double(c);
        parent[v] = std::uint32_t(u);
        open.push({g + h(vi), g, std::uint32_t(v)});
      }
    }
  }
  if (!found) return finish(PlanStatus::NoPath, "no feasible lattice path from start to goal");
  std::vector<std::size_t> nodes;
  for (std::size_t v = goal; v != std::numeric_limits<std::uint32_t>::max(); v = parent[v]) {
    nodes.push_back(v);
    if (v == start) break;
  }
  std::reverse(nodes.begin(), nodes.end());
  for (std::size_t v : nodes) {
    Waypoint wp;
    wp.pose = costs->pose(L.unlinear(v));
    wp.cost = double(costs->cost(v, &evaluated));
    res.waypoints.push_back(wp);
  }
  // the lattice reproduces start and goal up to rounding; report the requested positions exactly
  res.waypoints.front().pose.position = req.start.position;
  if (!snapped) res.waypoints.back().pose.position = req.goal.position;
  res.stats["length_steps"] = glen[goal];
  res.stats["deformation"] = gdef[goal];
  res.stats["objective"] = gval[goal];
  std::string msg;
  if (snapped) msg = "goal snapped to the nearest lattice node";
  if (req.goal.orientation.angularDistance(req.start.orientation) > 1e-9)
    msg += std::string(msg.empty() ? "" : "; ") + "orientation kept from the start (translation-only planner)";
  return finish(PlanStatus::Solved, msg);
}

}  // namespace pliant::planners
