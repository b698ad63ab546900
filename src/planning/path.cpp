#include "flatflight/planning/path.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "flatflight/error.hpp"
#include "text.hpp"

namespace flatflight::planning {
namespace {

// Octile distance in 3D: the length of the shortest 26-connected route without obstacles.
double octile(const Vector3d& d) {
  double a = std::abs(d.x()), b = std::abs(d.y()), c = std::abs(d.z());
  if (a < b) std::swap(a, b);
  if (b < c) std::swap(b, c);
  if (a < b) std::swap(a, b);
  return (a - b) + std::sqrt(2.0) * (b - c) + std::sqrt(3.0) * c;
}

struct Open {
  double f, g;
  long cell;
  // The heap's top is the smallest f; among equal f the largest g (deepest) first.
  bool operator<(const Open& o) const { return f > o.f || (f == o.f && g < o.g); }
};

// The point's clearance must be met before a path can start or end there.
void require_clear(const ObstacleSet& obstacles, const Vector3d& p, const std::string& field) {
  if (!p.allFinite()) throw InputError(field, "must be finite numbers");
  if (!obstacles.region().contains(p)) {
    throw InputError(field, detail::point(p) +
                                " is outside the bounds shrunk by the vehicle's radius, " +
                                detail::point(obstacles.region().min) + " to " +
                                detail::point(obstacles.region().max));
  }
  const ObstacleSet::Nearest n = obstacles.nearest(p);
  if (n.obstacle >= 0 && n.margin < 0.0) {
    const ConvexObstacle& o = obstacles.obstacles()[static_cast<std::size_t>(n.obstacle)];
    const std::string where = n.distance == 0.0
                                  ? "contains " + field + " " + detail::point(p)
                                  : "is " + detail::metres(n.distance) + " from " + field + " " +
                                        detail::point(p) + ", closer than the clearance " +
                                        detail::metres(o.inflation);
    throw InputError(o.name, where);
  }
}

// The search's per-cell state, kept per thread and reused: a fresh multi-megabyte array
// per search would cost more in first-touch page faults than the search itself. A cell's
// entries are valid only where its stamp equals the search's.
struct SearchWorkspace {
  std::vector<std::uint32_t> state;  // 2 stamp: seen, 2 stamp + 1: closed
  std::vector<float> g;
  std::vector<int> parent;
  std::vector<Open> heap;
  std::uint32_t stamp = 0;  // the search's: 2 * its number
  bool seen(std::size_t c) const { return state[c] >= stamp; }
  bool closed(std::size_t c) const { return state[c] == stamp + 1; }
  void close(std::size_t c) { state[c] = stamp + 1; }
  void visit(long cell, double cost, long from) {
    const std::size_t c = static_cast<std::size_t>(cell);
    state[c] = stamp;
    g[c] = static_cast<float>(cost);
    parent[c] = static_cast<int>(from);
  }
};

SearchWorkspace& search_workspace(std::size_t cells) {
  thread_local SearchWorkspace ws;
  if (ws.state.size() < cells || ws.stamp >= std::numeric_limits<std::uint32_t>::max() - 2) {
    const std::size_t n = std::max(cells, ws.state.size());
    ws.state.assign(n, 0);
    ws.g.resize(n);
    ws.parent.resize(n);
    ws.stamp = 0;
  }
  ws.stamp += 2;
  return ws;
}

}  // namespace

PathPlanner::PathPlanner(const ObstacleSet& obstacles, const PathOptions& options)
    : obstacles_(&obstacles), options_(options) {
  const AlignedBox& region = obstacles.region();
  const Vector3d size = region.size();
  double res = options.resolution;
  if (!std::isfinite(res) || res < 0.0) {
    throw InputError("resolution", "must be a non-negative number (0: automatic)");
  }
  if (res == 0.0) {
    const double volume = size.prod();
    res = std::max(0.5 * obstacles.clearance(),
                   std::cbrt(volume / static_cast<double>(options.max_cells_auto)));
  }
  const double slack = options.slack > 0.0 ? options.slack : 0.5 * res;
  if (!std::isfinite(slack)) throw InputError("slack", "must be a finite number");
  stats_.resolution = res;
  stats_.slack = slack;
  const auto count = [&](double extent) { return std::max(1.0, std::ceil(extent / res)); };
  const double cells = count(size.x()) * count(size.y()) * count(size.z());
  if (cells > static_cast<double>(options.max_cells)) {
    throw InputError("resolution", detail::metres(res) + " gives " + std::to_string(cells) +
                                       " grid cells, more than the limit " +
                                       std::to_string(options.max_cells));
  }
  nx_ = static_cast<int>(count(size.x()));
  ny_ = static_cast<int>(count(size.y()));
  nz_ = static_cast<int>(count(size.z()));
  // Centre the grid on the region.
  origin_ = region.centre() - 0.5 * res * Vector3d(nx_ - 1, ny_ - 1, nz_ - 1);
  stats_.cells = static_cast<long>(nx_) * ny_ * nz_;
  blocked_.assign(static_cast<std::size_t>(stats_.cells + 63) / 64, 0);

  // Centres outside the region shrunk by the slack are blocked (the region is convex, so a
  // step between two free centres stays in it): per axis, the index range that is inside.
  const int n_axis[3] = {nx_, ny_, nz_};
  int inside_lo[3], inside_hi[3];
  for (int d = 0; d < 3; ++d) {
    inside_lo[d] = static_cast<int>(std::ceil((region.min[d] + slack - origin_[d]) / res - 1e-9));
    inside_hi[d] = static_cast<int>(std::floor((region.max[d] - slack - origin_[d]) / res + 1e-9));
    inside_lo[d] = std::max(inside_lo[d], 0);
    inside_hi[d] = std::min(inside_hi[d], n_axis[d] - 1);
  }
  for (int k = 0; k < nz_; ++k) {
    const bool k_out = k < inside_lo[2] || k > inside_hi[2];
    for (int j = 0; j < ny_; ++j) {
      const bool jk_out = k_out || j < inside_lo[1] || j > inside_hi[1];
      for (int i = 0; i < nx_; ++i) {
        if (jk_out || i < inside_lo[0] || i > inside_hi[0]) set_blocked(index(i, j, k));
      }
    }
  }
  const double half_diagonal = 0.5 * std::sqrt(3.0) * res;
  std::vector<double> axis_gap[3];
  for (int o = 0; o < obstacles.size(); ++o) {
    const ConvexObstacle& ob = obstacles.obstacles()[static_cast<std::size_t>(o)];
    const double need = ob.inflation + slack + half_diagonal;
    int lo[3], hi[3];
    bool empty = false;
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::max(0, static_cast<int>(std::floor((ob.aabb.min[d] - need - origin_[d]) / res)));
      hi[d] = std::min(n_axis[d] - 1,
                       static_cast<int>(std::ceil((ob.aabb.max[d] + need - origin_[d]) / res)));
      empty = empty || lo[d] > hi[d];
    }
    if (empty) continue;
    if (ob.is_box) {
      // The distance to a box separates by axis: |c - box|^2 = sum_d gap_d(c_d)^2.
      for (int d = 0; d < 3; ++d) {
        axis_gap[d].resize(static_cast<std::size_t>(hi[d] - lo[d] + 1));
        for (int m = lo[d]; m <= hi[d]; ++m) {
          const double c = origin_[d] + res * m;
          const double gap = std::max({ob.aabb.min[d] - c, c - ob.aabb.max[d], 0.0});
          axis_gap[d][static_cast<std::size_t>(m - lo[d])] = gap * gap;
        }
      }
      const double need2 = need * need;
      for (int k = lo[2]; k <= hi[2]; ++k) {
        const double gk = axis_gap[2][static_cast<std::size_t>(k - lo[2])];
        for (int j = lo[1]; j <= hi[1]; ++j) {
          const double gjk = gk + axis_gap[1][static_cast<std::size_t>(j - lo[1])];
          if (gjk >= need2) continue;
          for (int i = lo[0]; i <= hi[0]; ++i) {
            if (gjk + axis_gap[0][static_cast<std::size_t>(i - lo[0])] < need2) {
              set_blocked(index(i, j, k));
            }
          }
        }
      }
      continue;
    }
    for (int k = lo[2]; k <= hi[2]; ++k) {
      for (int j = lo[1]; j <= hi[1]; ++j) {
        for (int i = lo[0]; i <= hi[0]; ++i) {
          const long cell = index(i, j, k);
          if (is_blocked(cell)) continue;
          if (obstacles.distance_lower_bound(origin_ + res * Vector3d(i, j, k), o) < need) {
            set_blocked(cell);
          }
        }
      }
    }
  }
  for (std::uint64_t word : blocked_) stats_.blocked += std::popcount(word);
}

Vector3d PathPlanner::centre(long cell) const {
  const long i = cell % nx_, j = (cell / nx_) % ny_, k = cell / (static_cast<long>(nx_) * ny_);
  return origin_ + stats_.resolution * Vector3d(static_cast<double>(i), static_cast<double>(j),
                                                static_cast<double>(k));
}

bool PathPlanner::blocked(const Vector3d& p) const {
  const Vector3d u = (p - origin_) / stats_.resolution;
  const long i = std::lround(u.x()), j = std::lround(u.y()), k = std::lround(u.z());
  if (i < 0 || j < 0 || k < 0 || i >= nx_ || j >= ny_ || k >= nz_) return true;
  return is_blocked(index(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k)));
}

// Free cells near p that p sees with `extra` to spare, nearest first.
std::vector<long> PathPlanner::entry_cells(const Vector3d& p, double extra) const {
  const double res = stats_.resolution;
  const Vector3d u = (p - origin_) / res;
  std::vector<std::pair<double, long>> found;
  for (int radius = 1; radius <= 4 && found.empty(); radius *= 2) {
    for (long k = std::lround(u.z()) - radius; k <= std::lround(u.z()) + radius; ++k) {
      for (long j = std::lround(u.y()) - radius; j <= std::lround(u.y()) + radius; ++j) {
        for (long i = std::lround(u.x()) - radius; i <= std::lround(u.x()) + radius; ++i) {
          if (i < 0 || j < 0 || k < 0 || i >= nx_ || j >= ny_ || k >= nz_) continue;
          const long cell = index(static_cast<int>(i), static_cast<int>(j), static_cast<int>(k));
          if (is_blocked(cell)) continue;
          const Vector3d c = centre(cell);
          if (obstacles_->segment_clear(p, c, extra)) found.push_back({(c - p).norm(), cell});
        }
      }
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<long> cells;
  for (const auto& f : found) cells.push_back(f.second);
  return cells;
}

std::vector<Vector3d> PathPlanner::find(const Vector3d& start, const Vector3d& goal,
                                        const std::string& start_field,
                                        const std::string& goal_field) {
  require_clear(*obstacles_, start, start_field);
  require_clear(*obstacles_, goal, goal_field);
  if ((goal - start).norm() == 0.0) throw InputError(goal_field, "equals " + start_field);
  const double slack = stats_.slack, res = stats_.resolution;
  const auto end_extra = [&](const Vector3d& p) {
    return std::clamp(0.5 * obstacles_->nearest(p).margin, 0.0, slack);
  };
  const double start_extra = end_extra(start), goal_extra = end_extra(goal);
  const double extra = std::min(start_extra, goal_extra);
  // A straight line is the shortest path: no search needed.
  if (obstacles_->segment_clear(start, goal, extra)) {
    raw_ = {start, goal};
    stats_.raw_vertices += 2;
    return raw_;
  }
  const std::string unreachable = "cannot be reached from " + start_field + " with the clearance " +
                                  detail::metres(obstacles_->clearance()) + " (grid resolution " +
                                  detail::metres(res) + ", corridor slack " +
                                  detail::metres(slack) + ")";
  const std::vector<long> sources = entry_cells(start, start_extra);
  const std::vector<long> targets = entry_cells(goal, goal_extra);
  if (sources.empty()) {
    throw InputError(goal_field, unreachable + ": no free grid cell next to " + start_field);
  }
  if (targets.empty()) {
    throw InputError(goal_field, unreachable + ": no free grid cell next to it");
  }

  SearchWorkspace& ws = search_workspace(static_cast<std::size_t>(stats_.cells));
  // Terminal costs of the goal's entry cells (few: a linear scan per goal cell reached).
  std::vector<std::pair<long, double>> terminal;
  for (long c : targets) terminal.push_back({c, (centre(c) - goal).norm()});
  std::sort(terminal.begin(), terminal.end());

  const double w = std::max(1.0, options_.heuristic_weight);
  std::vector<Open>& heap = ws.heap;
  heap.clear();
  const auto push = [&](const Open& o) {
    heap.push_back(o);
    std::push_heap(heap.begin(), heap.end());
  };
  for (long c : sources) {
    const double g0 = (centre(c) - start).norm();
    ws.visit(c, g0, -1);
    push({g0 + w * octile(goal - centre(c)), g0, c});
  }
  struct Step {
    long offset;
    int di, dj, dk;
    double cost;
  };
  std::array<Step, 26> steps;
  {
    int m = 0;
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0 && dk == 0) continue;
          steps[static_cast<std::size_t>(m++)] = {
              (static_cast<long>(dk) * ny_ + dj) * nx_ + di, di, dj, dk,
              res * std::sqrt(double(di * di + dj * dj + dk * dk))};
        }
  }

  double best = std::numeric_limits<double>::infinity();
  long best_cell = -1;
  long expansions = 0;
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end());
    const Open top = heap.back();
    heap.pop_back();
    if (top.f >= best) break;
    const std::size_t ci = static_cast<std::size_t>(top.cell);
    if (ws.closed(ci)) continue;
    ws.close(ci);
    ++expansions;
    const auto hit =
        std::lower_bound(terminal.begin(), terminal.end(), std::pair<long, double>{top.cell, -1.0});
    if (hit != terminal.end() && hit->first == top.cell && top.g + hit->second < best) {
      best = top.g + hit->second;
      best_cell = top.cell;
    }
    const int i = static_cast<int>(top.cell % nx_), j = static_cast<int>((top.cell / nx_) % ny_),
              k = static_cast<int>(top.cell / (static_cast<long>(nx_) * ny_));
    const bool interior = i > 0 && j > 0 && k > 0 && i + 1 < nx_ && j + 1 < ny_ && k + 1 < nz_;
    for (const Step& s : steps) {
      if (!interior) {
        const int a = i + s.di, b = j + s.dj, c = k + s.dk;
        if (a < 0 || b < 0 || c < 0 || a >= nx_ || b >= ny_ || c >= nz_) continue;
      }
      const long nb = top.cell + s.offset;
      const std::size_t ni = static_cast<std::size_t>(nb);
      if (is_blocked(nb) || ws.closed(ni)) continue;
      const double gn = top.g + s.cost;
      if (!ws.seen(ni) || gn < static_cast<double>(ws.g[ni])) {
        ws.visit(nb, gn, top.cell);
        const Vector3d cn = origin_ + res * Vector3d(i + s.di, j + s.dj, k + s.dk);
        push({gn + w * octile(goal - cn), gn, nb});
      }
    }
  }
  stats_.expansions += expansions;
  if (best_cell < 0) throw InputError(goal_field, unreachable);

  std::vector<Vector3d> route{goal};
  for (long c = best_cell; c >= 0; c = ws.parent[static_cast<std::size_t>(c)]) {
    route.push_back(centre(c));
  }
  route.push_back(start);
  std::reverse(route.begin(), route.end());
  raw_ = route;
  stats_.raw_vertices += static_cast<int>(route.size());
  return shorten(route);
}

std::vector<Vector3d> PathPlanner::shorten(const std::vector<Vector3d>& raw) const {
  const double slack = stats_.slack;
  const std::size_t n = raw.size();
  std::vector<Vector3d> out{raw.front()};
  std::size_t a = 0;
  while (a + 1 < n) {
    // A raw step is clear already; extend while the shortcut is certified.
    std::size_t reach = a + 1;
    for (std::size_t j = a + 2; j < n; ++j) {
      if (!obstacles_->segment_clear(raw[a], raw[j], slack)) break;
      reach = j;
    }
    out.push_back(raw[reach]);
    a = reach;
  }
  // One pass that drops a vertex whose neighbours see each other.
  for (std::size_t i = 1; i + 1 < out.size();) {
    if (obstacles_->segment_clear(out[i - 1], out[i + 1], slack)) {
      out.erase(out.begin() + static_cast<long>(i));
    } else {
      ++i;
    }
  }
  return out;
}

}  // namespace flatflight::planning
