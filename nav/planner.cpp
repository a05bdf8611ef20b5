// SPDX-License-Identifier: GPL-3.0-or-later
#include "nav/planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fuzzynav::nav {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Neighbour order: the four sides, then the four diagonals (ties go to the first).
constexpr int kDx[8] = {1, 0, -1, 0, 1, -1, -1, 1};
constexpr int kDy[8] = {0, 1, 0, -1, 1, 1, -1, -1};
// Step lengths in cost units: a side is kUnit, a diagonal sqrt(2) kUnit rounded (1.4142).
constexpr Planner::Cost kDiagonal = 14142;

Planner::Cost add(Planner::Cost a, Planner::Cost b) {
  if (a >= Planner::kNever || b >= Planner::kNever) return Planner::kNever;
  return std::min(a + b, Planner::kNever);
}

}  // namespace

Planner::Planner(const OccupancyGrid& grid, const PlannerSpec& spec, Point target)
    : grid_(&grid),
      spec_(spec),
      target_(target),
      width_(grid.width()),
      height_(grid.height()),
      open_(grid.cell_count()) {
  const std::size_t cells = grid.cell_count();
  g_.assign(cells, kNever);
  rhs_.assign(cells, kNever);
  cost_.assign(cells, static_cast<std::int32_t>(kUnit));
  on_path_.assign(cells, 0);
  path_.reserve(cells);
  pending_flag_.assign(cells, 0);
  pending_.reserve(cells);
  if (spec.algorithm == PlannerAlgorithm::AStar) {
    closed_.assign(cells, 0);
    parent_.assign(cells, -1);
    astar_cost_.assign(cells, static_cast<std::int32_t>(kUnit));
  }
  for (std::size_t c = 0; c < cells; ++c)
    if (grid.in_goal(static_cast<std::int32_t>(c))) goals_.push_back(static_cast<std::int32_t>(c));
  subgoal_ = target;
}

Planner::Cost Planner::heuristic(std::int32_t a, std::int32_t b) const {
  const Cost dx = std::abs(a % width_ - b % width_), dy = std::abs(a / width_ - b / width_);
  return kUnit * (std::max(dx, dy) - std::min(dx, dy)) + kDiagonal * std::min(dx, dy);
}

std::int32_t Planner::units(float cost) {
  if (cost == kBlocked) return kBlockedUnits;
  return static_cast<std::int32_t>(std::llround(static_cast<double>(cost) * static_cast<double>(kUnit)));
}

std::int32_t Planner::cost_seen(std::int32_t cell) const {
  return spec_.algorithm == PlannerAlgorithm::DStarLite ? cost_[static_cast<std::size_t>(cell)]
                                                        : astar_cost_[static_cast<std::size_t>(cell)];
}

// A side step costs the cell's units, a diagonal one 1.4142 times that, rounded.
Planner::Cost Planner::step_cost(int direction, std::int32_t cell_units) {
  if (cell_units == kBlockedUnits) return kNever;
  const Cost u = cell_units;
  return direction < 4 ? u : (u * kDiagonal + kUnit / 2) / kUnit;
}

// The cost of moving from a cell to its neighbour `to` in `direction`, as this search sees the
// costs (D* Lite: its snapshot; A*: its last search's).
Planner::Cost Planner::edge(std::int32_t to, int direction) const {
  return step_cost(direction, cost_seen(to));
}

Planner::Key Planner::key_of(std::int32_t cell) const {
  const std::size_t c = static_cast<std::size_t>(cell);
  const Cost m = std::min(g_[c], rhs_[c]);
  if (m >= kNever) return {kNever, kNever};
  return {add(add(m, heuristic(start_, cell)), km_), m};
}

void Planner::initialise() {
  std::fill(g_.begin(), g_.end(), kNever);
  std::fill(rhs_.begin(), rhs_.end(), kNever);
  for (std::size_t c = 0; c < cost_.size(); ++c) cost_[c] = units(grid_->cost(static_cast<std::int32_t>(c)));
  open_.clear();
  km_ = 0;
  last_start_ = -1;
  if (start_ < 0) start_ = goals_.empty() ? 0 : goals_.front();
  for (std::int32_t goal : goals_) {
    rhs_[static_cast<std::size_t>(goal)] = 0;
    open_.push(goal, key_of(goal));
  }
}

Planner::Cost Planner::best_successor(std::int32_t cell) const {
  const int x = cell % width_, y = cell / width_;
  Cost best = kNever;
  for (int k = 0; k < 8; ++k) {
    const int nx = x + kDx[k], ny = y + kDy[k];
    if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
    const std::int32_t n = ny * width_ + nx;
    best = std::min(best, add(edge(n, k), g_[static_cast<std::size_t>(n)]));
  }
  return best;
}

void Planner::update_vertex(std::int32_t cell) {
  const std::size_t c = static_cast<std::size_t>(cell);
  if (g_[c] != rhs_[c])
    open_.push(cell, key_of(cell));
  else
    open_.remove(cell);
}

void Planner::compute_shortest_path() {
  const std::size_t s = static_cast<std::size_t>(start_);
  // Costs are whole numbers (kUnit per cell side): keys compare exactly, so the stop is the
  // paper's, and a cell whose key ties with the start's is decided by g, never by rounding.
  while (!open_.empty() && (open_.top_key() < key_of(start_) || rhs_[s] > g_[s])) {
    const std::int32_t u = open_.top();
    const std::size_t ui = static_cast<std::size_t>(u);
    const Key old_key = open_.top_key();
    const Key new_key = key_of(u);
    ++expansions_;
    const int x = u % width_, y = u / width_;
    if (old_key < new_key) {
      open_.push(u, new_key);
    } else if (g_[ui] > rhs_[ui]) {
      g_[ui] = rhs_[ui];
      open_.remove(u);
      for (int k = 0; k < 8; ++k) {
        const int nx = x - kDx[k], ny = y - kDy[k];  // predecessor n -> u in direction k
        if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
        const std::int32_t n = ny * width_ + nx;
        const std::size_t ni = static_cast<std::size_t>(n);
        if (!grid_->in_goal(n)) rhs_[ni] = std::min(rhs_[ni], add(edge(u, k), g_[ui]));
        update_vertex(n);
      }
    } else {
      const Cost g_old = g_[ui];
      g_[ui] = kNever;
      for (int k = 0; k < 8; ++k) {
        const int nx = x - kDx[k], ny = y - kDy[k];
        if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
        const std::int32_t n = ny * width_ + nx;
        const std::size_t ni = static_cast<std::size_t>(n);
        if (rhs_[ni] == add(edge(u, k), g_old) && !grid_->in_goal(n)) rhs_[ni] = best_successor(n);
        update_vertex(n);
      }
      update_vertex(u);
    }
  }
}

bool Planner::apply_changes(std::span<const std::int32_t> cells) {
  bool any = false;
  for (std::int32_t v : cells) {
    const std::size_t vi = static_cast<std::size_t>(v);
    const std::int32_t now = units(grid_->cost(v));
    const std::int32_t before = cost_[vi];
    if (now == before) continue;
    any = true;
    cost_[vi] = now;
    const int x = v % width_, y = v / width_;
    for (int k = 0; k < 8; ++k) {
      const int nx = x - kDx[k], ny = y - kDy[k];  // the edge n -> v in direction k changed
      if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
      const std::int32_t n = ny * width_ + nx;
      if (grid_->in_goal(n)) continue;
      const std::size_t ni = static_cast<std::size_t>(n);
      const Cost c_old = step_cost(k, before);
      const Cost c_new = step_cost(k, now);
      if (c_old > c_new)
        rhs_[ni] = std::min(rhs_[ni], add(c_new, g_[vi]));
      else if (rhs_[ni] == add(c_old, g_[vi]))
        rhs_[ni] = best_successor(n);
      update_vertex(n);
    }
  }
  return any;
}

std::int32_t Planner::planning_start(Point robot) const {
  const std::int32_t cell = grid_->cell_of(robot);
  if (cell < 0) return -1;
  // The map as the planner saw it at its last plan; the grid's own costs before the first.
  auto open = [&](std::int32_t c) {
    return initialised_ ? cost_seen(c) != kBlockedUnits : !grid_->blocked(c);
  };
  if (open(cell)) return cell;
  // Out of a blocked cell: the nearest open cell within the inflation (and two cells more).
  const int reach = static_cast<int>(std::ceil(grid_->inflation() / grid_->resolution())) + 2;
  const int x = cell % width_, y = cell / width_;
  std::int32_t best = -1;
  double best_distance = kInfinity;
  for (int j = y - reach; j <= y + reach; ++j)
    for (int i = x - reach; i <= x + reach; ++i) {
      if (i < 0 || j < 0 || i >= width_ || j >= height_) continue;
      const std::int32_t c = j * width_ + i;
      if (!open(c) || grid_->occupied(c)) continue;
      const double d = distance(grid_->centre(c), robot);
      if (d < best_distance) {
        best_distance = d;
        best = c;
      }
    }
  return best;
}
bool Planner::astar(std::int32_t start) {
  // Heuristic: octile distance to the target cell less the goal disc's largest octile radius
  // (admissible and consistent: the octile distance is a metric, every cost per cell >= 1).
  const std::int32_t target_cell = grid_->cell_of(target_);
  Cost reach = 0;
  if (target_cell >= 0)
    for (std::int32_t goal : goals_) reach = std::max(reach, heuristic(goal, target_cell));
  auto h = [&](std::int32_t c) -> Cost {
    return target_cell < 0 ? 0 : std::max<Cost>(0, heuristic(c, target_cell) - reach);
  };
  std::fill(g_.begin(), g_.end(), kNever);
  std::fill(closed_.begin(), closed_.end(), std::uint8_t{0});
  open_.clear();
  g_[static_cast<std::size_t>(start)] = 0;
  parent_[static_cast<std::size_t>(start)] = -1;
  open_.push(start, {h(start), 0});
  std::int32_t reached = -1;
  while (!open_.empty()) {
    const std::int32_t u = open_.pop();
    const std::size_t ui = static_cast<std::size_t>(u);
    ++expansions_;
    if (grid_->in_goal(u) && !grid_->occupied(u)) {
      reached = u;
      break;
    }
    closed_[ui] = 1;
    const int x = u % width_, y = u / width_;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
      const std::int32_t n = ny * width_ + nx;
      const std::size_t ni = static_cast<std::size_t>(n);
      if (closed_[ni]) continue;
      const Cost c = edge(n, k);
      if (c >= kNever) continue;
      const Cost candidate = g_[ui] + c;
      if (candidate < g_[ni]) {
        g_[ni] = candidate;
        parent_[ni] = u;
        open_.push(n, {candidate + h(n), -candidate});  // ties: the deeper first
      }
    }
  }
  drop_path();
  if (reached < 0) return false;
  for (std::int32_t c = reached; c >= 0; c = parent_[static_cast<std::size_t>(c)]) path_.push_back(c);
  std::reverse(path_.begin(), path_.end());
  for (std::int32_t c : path_) on_path_[static_cast<std::size_t>(c)] = 1;
  astar_cost_of_path_ = g_[static_cast<std::size_t>(reached)];
  return true;
}

double Planner::fresh_astar_cost(Point from) {
  if (closed_.empty()) {
    closed_.assign(grid_->cell_count(), 0);
    parent_.assign(grid_->cell_count(), -1);
  }
  astar_cost_.resize(grid_->cell_count());
  for (std::size_t c = 0; c < astar_cost_.size(); ++c)
    astar_cost_[c] = units(grid_->cost(static_cast<std::int32_t>(c)));
  // A* with its own state: save and restore D* Lite's.
  const PlannerAlgorithm algorithm = spec_.algorithm;
  std::vector<Cost> saved_g = g_;
  std::vector<std::int32_t> saved_path = path_;
  const Cost saved_cost = astar_cost_of_path_;
  spec_.algorithm = PlannerAlgorithm::AStar;
  const std::int32_t start = planning_start(from);
  double result = kInfinity;
  if (start >= 0 && astar(start))
    result = static_cast<double>(astar_cost_of_path_) / kUnit * grid_->resolution();
  spec_.algorithm = algorithm;
  g_ = std::move(saved_g);
  drop_path();
  path_ = std::move(saved_path);
  for (std::int32_t c : path_) on_path_[static_cast<std::size_t>(c)] = 1;
  astar_cost_of_path_ = saved_cost;
  open_.clear();
  if (algorithm == PlannerAlgorithm::DStarLite) fresh_ = true;  // its open list is gone: start again
  return result;
}

void Planner::drop_path() {
  for (std::int32_t c : path_) on_path_[static_cast<std::size_t>(c)] = 0;
  path_.clear();
}

void Planner::extract_path(std::int32_t start) {
  drop_path();
  std::int32_t cell = start;
  path_.push_back(cell);
  const std::size_t limit = grid_->cell_count();
  while (!grid_->in_goal(cell) && path_.size() < limit) {
    const int x = cell % width_, y = cell / width_;
    std::int32_t next = -1;
    Cost best = kNever;
    for (int k = 0; k < 8; ++k) {
      const int nx = x + kDx[k], ny = y + kDy[k];
      if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) continue;
      const std::int32_t n = ny * width_ + nx;
      const Cost candidate = add(edge(n, k), g_[static_cast<std::size_t>(n)]);
      if (candidate < best) {
        best = candidate;
        next = n;
      }
    }
    if (next < 0 || best >= kNever) break;
    cell = next;
    path_.push_back(cell);
  }
  for (std::int32_t c : path_) on_path_[static_cast<std::size_t>(c)] = 1;
}

bool Planner::line_of_sight(Point from, Point to) const {
  const double length = distance(from, to);
  const double step = 0.5 * grid_->resolution();
  const int samples = static_cast<int>(std::ceil(length / step));
  // The robot's own surroundings do not count: it is already there.
  const double skip = grid_->inflation() + grid_->resolution();
  for (int s = 1; s <= samples; ++s) {
    const double t = static_cast<double>(s) / samples;
    const Point p{from.x + t * (to.x - from.x), from.y + t * (to.y - from.y)};
    if (t * length < skip) continue;
    const std::int32_t c = grid_->cell_of(p);
    if (c < 0 || grid_->blocked(c)) return false;
  }
  return true;
}
void Planner::choose_subgoal(Point robot) {
  path_length_ = 0.0;
  if (!has_path_ || path_.empty()) {
    subgoal_ = target_;
    return;
  }
  // The path from the robot: its position, then the cells' centres (the first cell's centre
  // only when it is an escape from a blocked cell, not the cell the robot stands in).
  const std::int32_t robot_cell = grid_->cell_of(robot);
  const std::size_t first = path_.front() == robot_cell ? 1 : 0;
  Point previous = robot;
  double travelled = 0.0;
  bool placed = false;
  std::size_t carrot_index = path_.size();  // the path cell just after the sub-goal
  for (std::size_t i = first; i < path_.size(); ++i) {
    const Point p = grid_->centre(path_[i]);
    const double d = distance(previous, p);
    if (!placed && travelled + d >= spec_.lookahead) {
      const double t = d > 0.0 ? (spec_.lookahead - travelled) / d : 0.0;
      subgoal_ = {previous.x + t * (p.x - previous.x), previous.y + t * (p.y - previous.y)};
      carrot_index = i;
      placed = true;
    }
    travelled += d;
    previous = p;
  }
  path_length_ = travelled;
  if (!placed) {
    // The rest of the path is shorter than the look-ahead: the target itself.
    subgoal_ = target_;
    if (line_of_sight(robot, target_)) return;
    carrot_index = path_.size();
    subgoal_ = grid_->centre(path_.back());
  }
  if (line_of_sight(robot, subgoal_)) return;
  // Pulled back along the path until the robot sees it.
  for (std::size_t i = carrot_index; i-- > first;) {
    const Point p = grid_->centre(path_[i]);
    if (i == first || line_of_sight(robot, p)) {
      subgoal_ = p;
      return;
    }
  }
}

std::size_t Planner::broken_invariants() const {
  std::size_t broken = 0;
  for (std::size_t c = 0; c < g_.size(); ++c) {
    const std::int32_t cell = static_cast<std::int32_t>(c);
    if (cost_[c] != units(grid_->cost(cell))) ++broken;
    const Cost expected = grid_->in_goal(cell) ? 0 : best_successor(cell);
    if (rhs_[c] != expected) ++broken;
    if (g_[c] != rhs_[c] && !open_.contains(cell)) ++broken;
  }
  return broken;
}

double Planner::path_cost() const {
  if (!has_path_ || path_.empty()) return kInfinity;
  const Cost cost = spec_.algorithm == PlannerAlgorithm::DStarLite
                        ? rhs_[static_cast<std::size_t>(path_.front())]
                        : astar_cost_of_path_;
  return static_cast<double>(cost) / kUnit * grid_->resolution();
}

void Planner::collect_changes() {
  for (std::int32_t cell : grid_->changed_costs()) {
    const std::size_t c = static_cast<std::size_t>(cell);
    if (pending_flag_[c]) continue;
    pending_flag_[c] = 1;
    pending_.push_back(cell);
  }
}

void Planner::clear_pending() {
  for (std::int32_t cell : pending_) pending_flag_[static_cast<std::size_t>(cell)] = 0;
  pending_.clear();
}

// Whether a change waiting to be planned with blocks the current path (a wall seen on it, or
// so near that its inflation covers it). Costs that merely rose wait for the next plan.
bool Planner::pending_blocks_path() const {
  for (std::int32_t cell : pending_) {
    const std::size_t c = static_cast<std::size_t>(cell);
    if (on_path_[c] && grid_->blocked(cell) && cost_seen(cell) != kBlockedUnits) return true;
  }
  return false;
}

// The path from the robot's planning start on: the cells before it dropped. False when the start
// is not on the path (the robot left it).
bool Planner::follow(std::int32_t start) {
  if (!has_path_ || path_.empty() || !on_path_[static_cast<std::size_t>(start)]) return false;
  const auto at = std::find(path_.begin(), path_.end(), start);
  if (at == path_.end()) return false;
  for (auto it = path_.begin(); it != at; ++it) on_path_[static_cast<std::size_t>(*it)] = 0;
  path_.erase(path_.begin(), at);
  return true;
}

bool Planner::update(Point robot, bool replan_due) {
  collect_changes();
  const bool fresh = fresh_ || !initialised_;
  const std::int32_t start = planning_start(robot);
  if (start < 0) {
    has_path_ = false;
    status_ = Status::NoStart;
    drop_path();
    subgoal_ = target_;
    return false;
  }
  // Between replans the robot follows the path it has, unless the map blocked that path, it
  // left the path, or it has none and the map changed.
  const bool replan = fresh || replan_due || pending_blocks_path() || (!has_path_ && !pending_.empty()) ||
                      (has_path_ && !on_path_[static_cast<std::size_t>(start)]);
  if (!replan) {
    follow(start);
    choose_subgoal(robot);
    status_ = has_path_ ? Status::Path : Status::NoPath;
    return has_path_;
  }

  if (spec_.algorithm == PlannerAlgorithm::DStarLite) {
    bool changed = false;
    if (fresh) {
      start_ = start;
      initialise();
      initialised_ = true;
      fresh_ = false;
      changed = true;
    } else if (!pending_.empty()) {
      changed = apply_changes(pending_);
    }
    clear_pending();
    if (last_start_ >= 0 && start != last_start_) km_ = add(km_, heuristic(last_start_, start));
    last_start_ = start;
    start_ = start;
    const long before = expansions_;
    compute_shortest_path();
    if (changed && expansions_ > before) ++replans_;
    // The search may stop with the start itself overconsistent (g > rhs, Koenig & Likhachev's
    // termination): its cost is rhs, and its successors, which the path follows, are consistent.
    has_path_ = rhs_[static_cast<std::size_t>(start)] < kNever;
    if (has_path_)
      extract_path(start);
    else
      drop_path();
  } else {
    // A*: searched again on the map as it is now, when it changed, the path is gone or left.
    const bool search = fresh || !pending_.empty() || !has_path_ || !follow(start);
    clear_pending();
    if (search) {
      initialised_ = true;
      fresh_ = false;
      for (std::size_t c = 0; c < astar_cost_.size(); ++c)
        astar_cost_[c] = units(grid_->cost(static_cast<std::int32_t>(c)));
      has_path_ = astar(start);
      ++replans_;
    }
  }
  choose_subgoal(robot);
  status_ = has_path_ ? Status::Path : Status::NoPath;
  return has_path_;
}

}  // namespace fuzzynav::nav
