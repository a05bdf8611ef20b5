// SPDX-License-Identifier: GPL-3.0-or-later
#include "nav/state.hpp"

#include <time.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "nav/occupancy_grid.hpp"
#include "nav/planner.hpp"

namespace fuzzynav::nav {

namespace {

double thread_cpu_seconds() {
  timespec now{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now) != 0) return 0.0;
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

double clamp_to(double value, double minimum, double maximum) {
  if (value < minimum) return minimum;
  if (value > maximum) return maximum;
  return value;
}

}  // namespace

std::string_view name_of(NavMode mode) {
  switch (mode) {
    case NavMode::Track:
      return "track";
    case NavMode::Backoff:
      return "backoff";
    case NavMode::Replan:
      return "replan";
    case NavMode::Turn:
      return "turn";
    case NavMode::NoPath:
      return "no_path";
    case NavMode::Unreachable:
      return "unreachable";
  }
  return "?";
}

// The recovery machine's memory: where the robot was over the last window, and the current
// manoeuvre.
struct NavigatorState::Recovery {
  std::vector<Point> ring;     // positions, one per navigation step, over the window
  std::vector<double> turned;  // |heading change| of each of those steps
  double turned_sum = 0.0;     // over the window
  double last_heading = 0.0;
  std::size_t count = 0;  // positions recorded since the ring was last cleared
  int attempts = 0;
  double since = 0.0;  // when the current state began
  Point from;          // where it began
};

NavigatorState::NavigatorState(const Navigator& navigator, std::unique_ptr<fuzzy::Evaluator> evaluator,
                               const RunContext& context)
    : navigator_(&navigator), evaluator_(std::move(evaluator)), context_(context) {
  if (!evaluator_) throw std::invalid_argument("a navigator needs an evaluator of its rulebase");
  if (evaluator_->input_count() != navigator.input_count() ||
      evaluator_->output_count() != navigator.output_count())
    throw std::invalid_argument("the navigator's evaluator does not match its rulebase (" +
                                std::to_string(evaluator_->input_count()) + " inputs, " +
                                std::to_string(evaluator_->output_count()) + " outputs; the rulebase has " +
                                std::to_string(navigator.input_count()) + " and " +
                                std::to_string(navigator.output_count()) + ")");
  for (const SectorSpec& sector : navigator.sectors) {
    const SectorGeometry g = resolve(sector, context.sensor_defaults);
    if (g.nothing_seen < g.range)
      throw std::invalid_argument("a sector's \"nothing seen\" reading (" + std::to_string(g.nothing_seen) +
                                  " m) is below its range (" + std::to_string(g.range) +
                                  " m): give the sector its own nothing_seen");
    sectors_.push_back(g);
  }
  features_.assign(navigator.features.size(), 0.0);
  inputs_.assign(navigator.input_count(), 0.0);
  outputs_.assign(navigator.output_count(), 0.0);
  previous_outputs_.assign(navigator.output_count(), 0.0);
  goal_ = context.target;

  const NavigatorSpec& spec = navigator.spec;
  if (spec.map.enabled) {
    const double margin = spec.map.margin;
    const Point min_corner{std::min(context.start.x, context.target.x) - margin,
                           std::min(context.start.y, context.target.y) - margin};
    const Point max_corner{std::max(context.start.x, context.target.x) + margin,
                           std::max(context.start.y, context.target.y) + margin};
    const double inflation =
        spec.map.inflation.value_or(default_inflation(context.footprint, spec.map.resolution));
    map_ = std::make_unique<OccupancyGrid>(spec.map, min_corner, max_corner, inflation,
                                           spec.planner.enabled ? spec.planner.clearance_weight : 0.0);
    map_->set_goal_region(context.target, context.goal_radius);
  }
  if (spec.planner.enabled) {
    if (!map_) throw std::invalid_argument("the planner needs the map layer");
    planner_ = std::make_unique<Planner>(*map_, spec.planner, context.target);
  }
  if (spec.recovery.enabled) {
    recovery_ = std::make_unique<Recovery>();
    const double period = context.navigation_period > 0.0 ? context.navigation_period : 0.05;
    const std::size_t steps = static_cast<std::size_t>(std::ceil(spec.recovery.window / period - 1e-9)) + 1;
    recovery_->ring.assign(std::max<std::size_t>(steps, 2), Point{});
    recovery_->turned.assign(recovery_->ring.size(), 0.0);
  }
}

NavigatorState::~NavigatorState() = default;

bool NavigatorState::wants_sector_rays() const { return map_ && navigator_->spec.map.use_sectors; }

const ScannerSpec* NavigatorState::scanner() const {
  return navigator_->spec.scanner.enabled ? &navigator_->spec.scanner : nullptr;
}

bool NavigatorState::scan_due(double time) const { return scanner() && time >= next_scan_ - 1e-9; }

NavigatorStats NavigatorState::stats() const {
  NavigatorStats s = stats_;
  if (planner_) {
    s.replans = planner_->replans();
    s.expansions = planner_->expansions();
  }
  if (map_) s.map_cells_known = map_->known_cells();
  return s;
}

std::vector<Point> NavigatorState::path() const {
  std::vector<Point> points;
  if (!planner_ || !planner_->has_path()) return points;
  for (std::int32_t cell : planner_->path()) points.push_back(map_->centre(cell));
  return points;
}

void NavigatorState::update_layers(const Observation& o) {
  if (!o.scan.empty()) {
    const double period = navigator_->spec.scanner.period;
    while (next_scan_ <= o.time + 1e-9) next_scan_ += period;
  }
  if (map_) {
    const double start = thread_cpu_seconds();
    const MapSpec& m = navigator_->spec.map;
    if (m.use_sectors && !o.sector_rays.empty()) map_->integrate(o.pose, o.sector_rays, m.max_ray_length);
    if (m.use_scanner && !o.scan.empty()) map_->integrate(o.pose, o.scan, m.max_ray_length);
    map_->commit();
    stats_.mapping_cpu_s += thread_cpu_seconds() - start;
  }
  if (planner_) {
    const double start = thread_cpu_seconds();
    const bool due = o.time >= next_plan_ - 1e-9;
    if (due) next_plan_ = o.time + navigator_->spec.planner.replan_period;
    planner_->update(o.pose.position(), due);
    stats_.planning_cpu_s += thread_cpu_seconds() - start;
  }
}

namespace {
// The gaps ahead of and behind the footprint that a set of rays shows: hits within the
// footprint's width (and 3 cm either side).
void gaps_of(std::span<const RayReading> rays, const Footprint& f, double& front, double& rear) {
  constexpr double kSideMargin = 0.03;
  for (const RayReading& ray : rays) {
    if (!ray.hit || !std::isfinite(ray.range)) continue;
    const double x = ray.range * std::cos(ray.angle), y = ray.range * std::sin(ray.angle);
    if (std::abs(y) > f.half_width + kSideMargin) continue;
    if (x > 0.0) front = std::min(front, x - f.front);
    if (x < 0.0) rear = std::min(rear, -x - f.rear);
  }
}
}  // namespace

void NavigatorState::measure_gaps(const Observation& o) {
  sector_gaps_ = {};
  gaps_of(o.sector_rays, context_.footprint, sector_gaps_.front, sector_gaps_.rear);
  if (!o.scan.empty()) {
    scan_gaps_ = {};
    gaps_of(o.scan, context_.footprint, scan_gaps_.front, scan_gaps_.rear);
    scan_at_ = o.pose.position();
  }
}

double NavigatorState::front_gap(Point here) const {
  return std::min(sector_gaps_.front, scan_gaps_.front - distance(here, scan_at_));
}

double NavigatorState::rear_gap(Point here) const {
  return std::min(sector_gaps_.rear, scan_gaps_.rear - distance(here, scan_at_));
}

void NavigatorState::choose_goal(const Observation&) {
  goal_ = planner_ && planner_->has_path() ? planner_->subgoal() : context_.target;
}

// Whether the robot can turn on the spot: no occupied cell within its bounding radius (and a
// cell's half diagonal). Without a map it cannot tell, and tries.
namespace {
bool room_to_turn(const OccupancyGrid* map, const Pose& pose, const Footprint& footprint) {
  if (!map) return true;
  const double reach = footprint.bounding_radius() + 0.5 * std::sqrt(2.0) * map->resolution();
  const int cells = static_cast<int>(std::ceil(reach / map->resolution()));
  const std::int32_t centre = map->cell_of(pose.position());
  if (centre < 0) return true;
  const int ci = map->column(centre), cj = map->row(centre);
  for (int j = cj - cells; j <= cj + cells; ++j)
    for (int i = ci - cells; i <= ci + cells; ++i) {
      if (i < 0 || j < 0 || i >= map->width() || j >= map->height()) continue;
      const std::int32_t cell = j * map->width() + i;
      if (map->occupied(cell) && distance(map->centre(cell), pose.position()) < reach) return false;
    }
  return true;
}

// Whether the strip behind the robot (`depth` beyond its rear edge) is free in the map.
bool room_behind(const OccupancyGrid* map, const Pose& pose, const Footprint& footprint, double depth) {
  if (!map) return true;
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  const double step = 0.5 * map->resolution();
  for (double back = 0.0; back <= depth + 1e-9; back += step)
    for (double side = -footprint.half_width; side <= footprint.half_width + 1e-9; side += step) {
      const double bx = -footprint.rear - back, by = side;
      const std::int32_t cell = map->cell_of({pose.x + c * bx - s * by, pose.y + s * bx + c * by});
      if (cell >= 0 && map->occupied(cell)) return false;
    }
  return true;
}
}  // namespace

void NavigatorState::recover(const Observation& o) {
  const NavigatorSpec& spec = navigator_->spec;
  const Point here = o.pose.position();

  // No path in the known map: look around (turn on the spot where there is room), and give up
  // after `unreachable_after`.
  if (planner_ && planner_->status() != Planner::Status::NoStart) {
    double& since = no_path_since_;
    if (planner_->status() == Planner::Status::NoPath) {
      if (since < 0.0) since = o.time;
      if (o.time - since >= spec.planner.unreachable_after - 1e-9) {
        mode_ = NavMode::Unreachable;
        command_ = {};
        return;
      }
      mode_ = NavMode::NoPath;
      const bool turn = !scanner() && room_to_turn(map_.get(), o.pose, context_.footprint);
      command_ = {0.0, turn ? 0.5 * spec.recovery.turn_rate : 0.0};
      return;
    }
    since = -1.0;
    if (mode_ == NavMode::NoPath) mode_ = NavMode::Track;
  }
  if (!recovery_) return;
  const RecoverySpec& rs = spec.recovery;
  Recovery& r = *recovery_;
  auto restart_window = [&] {
    r.count = 0;
    r.turned_sum = 0.0;
    std::fill(r.turned.begin(), r.turned.end(), 0.0);
  };
  switch (mode_) {
    case NavMode::Track: {
      // The guard: something straight ahead, closer than the robot needs to stop.
      const double speed = std::max(0.0, o.forward_speed);
      const bool blocked_ahead =
          command_.speed > 0.0 && front_gap(here) < rs.stop_distance + speed * rs.brake_time;
      // Progress: over the window the robot moved at least min_progress, or it was turning (by
      // more than a quarter turn: a robot turning round towards its path is not stuck).
      const std::size_t slot = r.count % r.ring.size();
      const double turned = r.count > 0 ? std::abs(wrap_angle(o.pose.heading - r.last_heading)) : 0.0;
      r.turned_sum += turned - r.turned[slot];
      r.turned[slot] = turned;
      r.ring[slot] = here;
      r.last_heading = o.pose.heading;
      ++r.count;
      if (r.count < r.ring.size() && !blocked_ahead) return;
      const Point before = r.ring[r.count % r.ring.size()];  // the oldest: a window ago
      constexpr double kTurning = 0.5 * std::numbers::pi;
      if (blocked_ahead && r.attempts >= rs.max_attempts) command_.speed = 0.0;
      const bool progress = distance(here, before) >= rs.min_progress || r.turned_sum > kTurning;
      if ((!blocked_ahead && progress) || r.attempts >= rs.max_attempts) return;
      ++r.attempts;
      ++stats_.recoveries;
      mode_ = NavMode::Backoff;
      r.since = o.time;
      r.from = here;
      [[fallthrough]];
    }
    case NavMode::Backoff: {
      const bool done = distance(here, r.from) >= rs.backoff_distance ||
                        o.time - r.since >= rs.backoff_time || rear_gap(here) < rs.stop_distance ||
                        !room_behind(map_.get(), o.pose, context_.footprint, 0.15);
      if (!done) {
        command_ = {-rs.backoff_speed, 0.0};
        return;
      }
      mode_ = NavMode::Replan;
      if (planner_) planner_->request_fresh_plan();
      command_ = {};
      r.since = o.time;
      return;
    }
    case NavMode::Replan:
      mode_ = NavMode::Turn;
      r.since = o.time;
      [[fallthrough]];
    case NavMode::Turn: {
      const double bearing = bearing_to(o.pose, goal_);
      if (std::abs(bearing) <= rs.turn_tolerance || o.time - r.since >= rs.turn_time ||
          !room_to_turn(map_.get(), o.pose, context_.footprint)) {
        mode_ = NavMode::Track;
        restart_window();
        r.ring[0] = here;
        r.last_heading = o.pose.heading;
        r.count = 1;
        return;
      }
      command_ = {0.0, bearing > 0.0 ? rs.turn_rate : -rs.turn_rate};
      return;
    }
    case NavMode::NoPath:
    case NavMode::Unreachable:
      return;
  }
}

Command NavigatorState::step(const Observation& o) {
  time_ = o.time;
  pose_ = o.pose;
  forward_speed_ = o.forward_speed;
  yaw_rate_ = o.yaw_rate;
  if (mode_ == NavMode::Unreachable) {
    command_ = {};
    return command_;
  }
  if (recovery_) measure_gaps(o);
  update_layers(o);
  choose_goal(o);

  // The features, then the rulebase.
  const Point target = context_.target;
  for (std::size_t i = 0; i < navigator_->features.size(); ++i) {
    const BoundFeature& f = navigator_->features[i];
    double value = 0.0;
    switch (f.kind) {
      case FeatureKind::GoalBearing:
        value = bearing_to(o.pose, goal_);
        break;
      case FeatureKind::GoalDistance:
        value = distance(o.pose.position(), goal_);
        break;
      case FeatureKind::TargetBearing:
        value = bearing_to(o.pose, target);
        break;
      case FeatureKind::TargetDistance:
        value = distance(o.pose.position(), target);
        break;
      case FeatureKind::Sector:
        value = f.sector < o.sectors.size() ? o.sectors[f.sector] : sectors_[f.sector].nothing_seen;
        break;
      case FeatureKind::ForwardSpeed:
        value = o.forward_speed;
        break;
      case FeatureKind::LateralSpeed:
        value = o.lateral_speed;
        break;
      case FeatureKind::YawRate:
        value = o.yaw_rate;
        break;
      case FeatureKind::PreviousOutput:
        value = previous_outputs_[f.output];
        break;
    }
    features_[i] = value;
    inputs_[f.input] = f.clamp ? clamp_to(value, f.minimum, f.maximum) : value;
  }
  evaluator_->evaluate(inputs_, outputs_);
  command_.speed = outputs_[navigator_->speed_output];
  command_.yaw_rate = outputs_[navigator_->yaw_rate_output];
  undefined_ = !std::isfinite(command_.speed) || !std::isfinite(command_.yaw_rate);
  if (!std::isfinite(command_.speed)) command_.speed = 0.0;
  if (!std::isfinite(command_.yaw_rate)) command_.yaw_rate = 0.0;

  // The layers above the rulebase may take over the command.
  if (planner_ || recovery_) recover(o);

  for (std::size_t i = 0; i < outputs_.size(); ++i)
    previous_outputs_[i] = std::isfinite(outputs_[i]) ? outputs_[i] : 0.0;
  previous_outputs_[navigator_->speed_output] = command_.speed;
  previous_outputs_[navigator_->yaw_rate_output] = command_.yaw_rate;
  return command_;
}

}  // namespace fuzzynav::nav
