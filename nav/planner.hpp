// SPDX-License-Identifier: GPL-3.0-or-later
// The global planner on the occupancy grid, under the freespace assumption (unknown cells are
// free): D* Lite (Koenig & Likhachev, "D* Lite", AAAI 2002, the optimised version of their
// Fig. 4), which searches from the goal towards the robot and repairs only the part of its
// search that a change of the map affects, or A* (Hart, Nilsson, Raphael 1968) searched again
// whenever the map changes on the current path.
//
// The graph is the grid's 8-connected cells; the edge from u to a neighbour v costs
// |u - v| x cost(v) (the cost per metre of the cell entered, nav/occupancy_grid.hpp), so a
// path keeps off walls where it can and never enters a blocked cell. Leaving a cell costs
// nothing of its own, so a robot that stands in a blocked cell (pushed there by localisation
// noise, or by a wall it saw late) still gets a path out: its plan starts from the nearest
// unblocked cell. The goal is every cell of the goal disc. The heuristic is the octile
// distance, consistent because every cost per metre is at least 1.
//
// The sub-goal is the point `lookahead` metres along the path from the robot, pulled back
// along the path until the straight line from the robot to it crosses no blocked cell (pure
// pursuit with line of sight); the target itself once the rest of the path is shorter.
//
// Sized once for the grid: nothing allocates after construction.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "nav/detail/indexed_heap.hpp"
#include "nav/geometry.hpp"
#include "nav/navigator.hpp"
#include "nav/occupancy_grid.hpp"

namespace fuzzynav::nav {

class Planner {
 public:
  // Path costs are whole numbers: kUnit per cell side (a diagonal 1.4142 kUnit) times the cells'
  // costs, rounded, so that D* Lite's keys compare exactly (no tie decided by rounding).
  using Cost = std::int64_t;
  static constexpr Cost kUnit = 10000;
  static constexpr Cost kNever = std::numeric_limits<Cost>::max() / 4;  // no path

  // The goal region must already be set on the grid (OccupancyGrid::set_goal_region).
  Planner(const OccupancyGrid& grid, const PlannerSpec& spec, Point target);

  // One planning step with the robot at `robot`: takes in the cost changes of the grid's last
  // commit(). With `replan_due`, or when a change blocks the current path (a cell of it
  // became blocked), when the robot left the path, or when there is no path and the map changed,
  // it repairs (or redoes) the plan and extracts the path; otherwise it keeps the changes for
  // the next plan and follows the path it has. Then the sub-goal. Returns whether a path exists.
  bool update(Point robot, bool replan_due = true);
  // The next update() plans afresh (the recovery's "replan"), whatever changed.
  void request_fresh_plan() { fresh_ = true; }

  // What the last update found: a path; no path to the goal in the known map; or no cell to
  // plan from (the robot outside the map, or in a passage its inflation closes).
  enum class Status { Path, NoPath, NoStart };
  Status status() const { return status_; }
  bool has_path() const { return has_path_; }
  // The sub-goal of the last update (the target without a path).
  Point subgoal() const { return subgoal_; }
  // The cells of the last path, from the robot's planning start to a goal cell.
  std::span<const std::int32_t> path() const { return path_; }
  // The path's cost, in metres weighted by the cells' costs (infinity without a path).
  double path_cost() const;
  // The path's length in metres, from the robot through the path's cell centres.
  double path_length() const { return path_length_; }
  long replans() const { return replans_; }
  long expansions() const { return expansions_; }
  const PlannerSpec& spec() const { return spec_; }

  // D* Lite's invariants, for tests: the cells whose rhs is not the best of its successors' g plus
  // the edge (goal cells: 0), or whose g differs from rhs without being in the open list, and
  // the cells whose cost as the search sees it differs from the grid's. 0 when sound.
  std::size_t broken_invariants() const;

  // A fresh A* search on the grid as it is now, from `from` to the goal disc: the cost of the
  // best path (infinity when there is none). For tests (it allocates; D* Lite plans afresh after).
  double fresh_astar_cost(Point from);

 private:
  struct Key {
    Cost k1 = 0;
    Cost k2 = 0;
    friend bool operator<(const Key& a, const Key& b) { return a.k1 < b.k1 || (a.k1 == b.k1 && a.k2 < b.k2); }
  };

  std::int32_t planning_start(Point robot) const;
  Cost heuristic(std::int32_t a, std::int32_t b) const;
  static constexpr std::int32_t kBlockedUnits = -1;
  static std::int32_t units(float cost);  // a cell's cost per side step, in kUnit (kBlockedUnits)
  static Cost step_cost(int direction, std::int32_t cell_units);
  Cost edge(std::int32_t to, int direction) const;
  Key key_of(std::int32_t cell) const;
  void initialise();
  void update_vertex(std::int32_t cell);
  Cost best_successor(std::int32_t cell) const;
  void compute_shortest_path();
  bool apply_changes(std::span<const std::int32_t> cells);  // whether a cost changed
  void collect_changes();
  void clear_pending();
  bool pending_blocks_path() const;
  std::int32_t cost_seen(std::int32_t cell) const;  // the cost as the last plan saw it, in units
  bool follow(std::int32_t start);
  void drop_path();
  bool astar(std::int32_t start);
  void extract_path(std::int32_t start);
  void choose_subgoal(Point robot);
  bool line_of_sight(Point from, Point to) const;

  const OccupancyGrid* grid_;
  PlannerSpec spec_;
  Point target_;
  int width_;
  int height_;
  std::vector<Cost> g_;
  std::vector<Cost> rhs_;
  std::vector<std::int32_t> cost_;        // the costs D* Lite's search has seen, in units
  std::vector<std::int32_t> astar_cost_;  // the costs of A*'s last search
  std::vector<std::uint8_t> pending_flag_;
  std::vector<std::int32_t> pending_;  // cells whose cost changed since the last plan
  detail::IndexedHeap<Key> open_;
  std::vector<std::uint8_t> closed_;  // A*
  std::vector<std::int32_t> parent_;  // A*
  std::vector<std::uint8_t> on_path_;
  std::vector<std::int32_t> path_;
  std::vector<std::int32_t> goals_;
  Cost km_ = 0;
  Cost astar_cost_of_path_ = kNever;
  std::int32_t last_start_ = -1;
  std::int32_t start_ = -1;
  bool initialised_ = false;
  bool fresh_ = true;
  bool has_path_ = false;
  Status status_ = Status::NoPath;
  Point subgoal_;
  double path_length_ = 0.0;
  long replans_ = 0;
  long expansions_ = 0;
};

}  // namespace fuzzynav::nav
