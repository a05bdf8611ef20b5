// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/run.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "sim/random.hpp"
#include "sim/sensors.hpp"
#include "vehicle/dynamics.hpp"
#include "vehicle/impact.hpp"

namespace fuzzynav::sim {

// ---------------------------------------------------------------------------------------------
// Connecting the parts

Footprint footprint_of(const vehicle::Params& params) {
  return {params.footprint.front, params.footprint.rear, params.footprint.half_width};
}

vehicle::Ground vehicle_ground(const Ground& ground) {
  const double steepest = std::sin(ground.slope);
  return {ground.mu, ground.rolling_resistance, std::asin(steepest * std::cos(ground.slope_direction)),
          std::asin(steepest * std::sin(ground.slope_direction))};
}

void apply_mu_override(Scenario& scenario, double mu) {
  constexpr double kMaxMu = 2.0;  // Ground::serialize's limit
  const double factor = mu / scenario.ground.mu;
  for (GroundZone& zone : scenario.zones)
    if (zone.mu) zone.mu = std::min(kMaxMu, *zone.mu * factor);
  scenario.ground.mu = mu;
}

std::vector<Region> regions_from_metadata(const Scenario& scenario) {
  std::vector<Region> regions;
  if (scenario.metadata.empty()) return regions;
  const nlohmann::ordered_json meta = nlohmann::ordered_json::parse(scenario.metadata, nullptr, false);
  if (meta.is_discarded() || !meta.is_object()) return regions;
  const auto sectors = meta.find("sectors");
  if (sectors == meta.end() || !sectors->is_object()) return regions;
  auto point = [](const nlohmann::ordered_json& p, Vec2& out) {
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) return false;
    out = {p[0].get<double>(), p[1].get<double>()};
    return std::isfinite(out.x) && std::isfinite(out.y);
  };
  for (const auto& [name, value] : sectors->items()) {
    Vec2 from, to;
    if (!value.is_object() || !value.contains("from") || !value.contains("to") ||
        !point(value["from"], from) || !point(value["to"], to))
      return {};
    regions.push_back({name,
                       {{std::min(from.x, to.x), std::min(from.y, to.y)},
                        {std::max(from.x, to.x), std::max(from.y, to.y)}}});
  }
  return regions;
}

std::string_view name_of(EndReason reason) {
  switch (reason) {
    case EndReason::GoalReached:
      return "goal_reached";
    case EndReason::TimeLimit:
      return "time_limit";
    case EndReason::Stuck:
      return "stuck";
    case EndReason::Diverged:
      return "diverged";
    case EndReason::Unreachable:
      return "unreachable";
    case EndReason::Stopped:
      return "stopped";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------------------------
// The loop

namespace {

constexpr std::array<const char*, vehicle::kStateSize> kStateNames{
    "x", "y", "yaw", "u", "v", "r", "omega_right", "omega_left", "caster_front", "caster_rear"};

// A collision ends when the body has not touched the robot for this long; touching it again
// later is a new collision (sliding along a wall is one collision, not one per step).
constexpr double kCollisionGap = 0.1;  // s

// The stuck detector keeps at most this many positions (longer windows sample coarser).
constexpr long kStuckSamples = 1000;

}  // namespace

// Which variable made a step non-finite: an input, else the first state variable whose
// derivative, or whose value after one of RK4's stages (or Euler's step), is not finite.
const char* non_finite_variable(const vehicle::Params& params, const vehicle::State& state,
                                const vehicle::Input& input, const vehicle::Ground& ground, double dt) {
  if (!std::isfinite(input.omega_right)) return "input.omega_right";
  if (!std::isfinite(input.omega_left)) return "input.omega_left";
  if (!std::isfinite(ground.mu) || !std::isfinite(ground.rolling_resistance) ||
      !std::isfinite(ground.slope_x) || !std::isfinite(ground.slope_y))
    return "ground";
  const vehicle::StateVector x = vehicle::to_vector(state);
  for (int i = 0; i < vehicle::kStateSize; ++i)
    if (!std::isfinite(x[i])) return kStateNames[static_cast<std::size_t>(i)];
  const double stages[] = {0.0, 0.5 * dt, 0.5 * dt, dt};
  vehicle::StateVector k = vehicle::StateVector::Zero();
  for (double h : stages) {
    const vehicle::StateVector probe = x + h * k;
    for (int i = 0; i < vehicle::kStateSize; ++i)
      if (!std::isfinite(probe[i])) return kStateNames[static_cast<std::size_t>(i)];
    k = vehicle::derivatives(params, probe, input, ground);
    for (int i = 0; i < vehicle::kStateSize; ++i)
      if (!std::isfinite(k[i])) return kStateNames[static_cast<std::size_t>(i)];
  }
  const vehicle::StateVector after = x + dt * k;
  for (int i = 0; i < vehicle::kStateSize; ++i)
    if (!std::isfinite(after[i])) return kStateNames[static_cast<std::size_t>(i)];
  return "state";
}

const char* non_finite_outputs_variable(const vehicle::Params& params, const vehicle::State& state,
                                        const vehicle::Input& input, const vehicle::Ground& ground,
                                        double dt) {
  const char* variable = non_finite_variable(params, state, input, ground, dt);
  return std::string_view(variable) == "state" ? "tire forces" : variable;
}

// Whether the model's forces and accelerations at a state are all finite (what the trace and
// the metrics read).
bool outputs_finite(const vehicle::Outputs& o) {
  for (const auto& w : o.wheels)
    if (!std::isfinite(w.slip_ratio) || !std::isfinite(w.slip_angle) || !std::isfinite(w.fx) ||
        !std::isfinite(w.fy) || !std::isfinite(w.fz) || !std::isfinite(w.motor_torque))
      return false;
  return std::isfinite(o.u_dot) && std::isfinite(o.v_dot) && std::isfinite(o.r_dot);
}

namespace {

bool inside(const Bounds& box, Vec2 p) {
  return p.x >= box.min.x && p.x <= box.max.x && p.y >= box.min.y && p.y <= box.max.y;
}

double thread_cpu_seconds() {
  timespec now{};
  if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now) != 0) return 0.0;
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

// Evaluator::clone() is called by each run's constructor; one at a time, so that a backend
// whose clone reads shared state without locks (fuzzylite's engine copy) stays safe.
std::mutex g_clone_mutex;

}  // namespace

struct Simulation::Impl {
  // Shared, const.
  const Scenario& scenario;
  const World& world;
  const vehicle::Params& params;
  const nav::Navigator& navigation;
  const RunOptions options;

  // Owned.
  std::unique_ptr<nav::NavigatorState> navigator;  // with its clone of the rulebase's evaluator
  std::unique_ptr<control::Controller> controller;
  Footprint footprint;
  std::unique_ptr<SectorArray> sectors;  // the navigator's sectors
  std::unique_ptr<SectorArray>
      metric_sectors;  // the scenario's side sectors, when the navigator has none like them
  std::unique_ptr<Scanner> scanner;
  LocalQuery contact_query;
  LocalQuery clearance_query;
  Random sensor_noise;
  Random localisation_noise;
  Random scan_noise;
  std::vector<vehicle::Ground> zone_grounds;  // index = World zone index
  vehicle::Ground base_ground;

  double dt = 0.001;
  vehicle::Integrator integrator = vehicle::Integrator::rk4;
  long navigation_every = 50;  // physics steps
  long control_every = 5;
  long trace_every = 1;  // navigation periods per trace row
  long step_limit = 0;
  long stuck_every = 1;  // navigation periods per stuck sample
  long stuck_span = 0;   // samples per window

  std::vector<SectorReading> sector_truth;
  std::vector<double> sector_readings;  // with noise: what the navigator reads
  std::vector<nav::RayReading> sector_rays;
  std::vector<nav::RayReading> scan;
  std::vector<SectorReading> metric_truth;
  std::size_t left_sector = 0, right_sector = 0;  // in metric_truth (or sector_truth)
  bool side_sectors_shared = false;               // the navigator reads the scenario's side sectors
  std::vector<Contact> contacts;
  std::vector<double> last_contact_time;  // per body
  std::vector<Vec2> stuck_ring;
  std::vector<double> region_sum_squares;

  RunResult result;
  bool done = false;

  Impl(const RunSetup& setup, RunOptions run_options)
      : scenario(*setup.scenario),
        world(*setup.world),
        params(*setup.vehicle),
        navigation(*setup.navigation),
        options(std::move(run_options)),
        footprint(footprint_of(params)),
        contact_query(world, footprint.bounding_radius(), 0.25),
        clearance_query(world, footprint.bounding_radius() + scenario.sensors.range, 0.25),
        sensor_noise(scenario.sensors.seed),
        localisation_noise(scenario.localisation.seed),
        scan_noise(setup.navigation->spec.scanner.seed) {
    std::unique_ptr<fuzzy::Evaluator> evaluator;
    {
      const std::lock_guard<std::mutex> lock(g_clone_mutex);
      evaluator = setup.navigator->clone();
    }
    const SensorSetup& sensor_setup = scenario.sensors;
    nav::RunContext context;
    context.start = {scenario.start.x, scenario.start.y, scenario.start.heading};
    context.target = {scenario.target.x, scenario.target.y};
    context.goal_radius = scenario.goal_radius;
    context.footprint = {footprint.front, footprint.rear, footprint.half_width};
    context.sensor_defaults = {0.0, sensor_setup.cone_width, sensor_setup.rays_per_sector, sensor_setup.range,
                               sensor_setup.nothing_seen};
    context.navigation_period = scenario.timing.navigation_period;
    navigator = std::make_unique<nav::NavigatorState>(navigation, std::move(evaluator), context);

    // The navigator's sectors; the centre-deviation metric reads the scenario's side sectors,
    // from the navigator's readings when it has the same sectors (the paper's navigator does).
    sectors = std::make_unique<SectorArray>(world, navigator->sectors(), footprint);
    sector_truth.resize(sectors->size());
    sector_readings.resize(sectors->size());
    if (navigator->wants_sector_rays()) sector_rays.resize(sectors->ray_count());
    if (const nav::ScannerSpec* spec = navigator->scanner()) {
      scanner = std::make_unique<Scanner>(world, *spec);
      scan.resize(scanner->ray_count());
    }
    nav::SectorGeometry left = context.sensor_defaults, right = context.sensor_defaults;
    left.centre = kSectorCentres[static_cast<std::size_t>(Sector::Left)];
    right.centre = kSectorCentres[static_cast<std::size_t>(Sector::Right)];
    const auto found_left = std::find(navigator->sectors().begin(), navigator->sectors().end(), left);
    const auto found_right = std::find(navigator->sectors().begin(), navigator->sectors().end(), right);
    if (found_left != navigator->sectors().end() && found_right != navigator->sectors().end()) {
      side_sectors_shared = true;
      left_sector = static_cast<std::size_t>(found_left - navigator->sectors().begin());
      right_sector = static_cast<std::size_t>(found_right - navigator->sectors().begin());
    } else {
      const nav::SectorGeometry sides[] = {left, right};
      metric_sectors = std::make_unique<SectorArray>(world, sides, footprint);
      metric_truth.resize(2);
      left_sector = 0;
      right_sector = 1;
    }
    control::ControllerOptions controller_options;
    controller_options.initial_mu = params.nominal_friction;
    if (options.controller) controller_options = *options.controller;
    controller = control::make_controller(name_of(scenario.controller), params, controller_options);

    dt = scenario.timing.physics_step;
    switch (scenario.timing.integrator) {
      case IntegratorChoice::Vehicle:
        integrator = params.integrator;
        break;
      case IntegratorChoice::Rk4:
        integrator = vehicle::Integrator::rk4;
        break;
      case IntegratorChoice::SemiImplicitEuler:
        integrator = vehicle::Integrator::semi_implicit_euler;
        break;
    }
    const double ratio = scenario.timing.navigation_period / dt;
    navigation_every = std::lround(ratio);
    if (navigation_every < 1 || std::abs(ratio - static_cast<double>(navigation_every)) > 1e-6 * ratio)
      throw std::invalid_argument("the navigation period must be a whole multiple of the physics step");
    control_every = std::max(1L, std::lround(control::kControlPeriod / dt));
    step_limit = static_cast<long>(std::ceil(scenario.timing.time_limit / dt - 1e-9));
    const long navigation_periods = step_limit / navigation_every + 2;
    trace_every = std::max(1L, navigation_periods / static_cast<long>(kMaxTraceRows) + 1);
    result.trace_period_s = static_cast<double>(trace_every * navigation_every) * dt;
    for (const std::string& name : navigation.input_names) result.input_names.push_back(name);
    if (options.record_trace) {
      const std::size_t rows = static_cast<std::size_t>(navigation_periods / trace_every + 3);
      result.trace.reserve(rows);
      result.trace_inputs.reserve(rows * navigation.input_count());
    }
    result.collision_events.reserve(kMaxCollisionEvents);

    const double window_periods = scenario.stuck.window / scenario.timing.navigation_period;
    stuck_every = std::max(1L, static_cast<long>(std::ceil(window_periods / kStuckSamples)));
    stuck_span = std::max(1L, std::lround(window_periods / static_cast<double>(stuck_every)));
    if (scenario.stuck.enabled) stuck_ring.assign(static_cast<std::size_t>(stuck_span + 1), Vec2{});

    // A footprint meets at most a few primitives at once; each gives at most two points.
    contacts.reserve(std::min<std::size_t>(2 * (world.segments().size() + world.circles().size()), 256));
    last_contact_time.assign(world.body_count(), -std::numeric_limits<double>::infinity());
    base_ground = vehicle_ground(world.base_ground());
    for (std::size_t i = 0; i < world.zone_count(); ++i)
      zone_grounds.push_back(vehicle_ground(world.zone_ground(i)));

    Metrics& m = result.metrics;
    m.controller = std::string(controller->name());
    m.engine = std::string(navigator->evaluator().backend());
    m.navigator = navigation.spec.name;
    m.integrator = std::string(vehicle::name_of(integrator));
    m.diverged_variable.reserve(32);
    for (const Region& region : options.regions) m.regions.push_back({region.name});
    region_sum_squares.assign(options.regions.size(), 0.0);
  }

  const vehicle::Ground& ground_under(Vec2 position) const {
    if (zone_grounds.empty()) return base_ground;
    const int zone = world.zone_at(position);
    return zone < 0 ? base_ground : zone_grounds[static_cast<std::size_t>(zone)];
  }

  // Not noexcept: the navigator's evaluate is a virtual call that the fuzzylite backend may leave
  // with an exception (std::bad_alloc, fl::Exception); the native engine's never throws, and
  // nothing else here does (buffers are sized in the constructor).
  void run() {
    Metrics& m = result.metrics;
    const auto wall_start = std::chrono::steady_clock::now();
    const double cpu_start = thread_cpu_seconds();

    vehicle::State state;
    state.x = scenario.start.x;
    state.y = scenario.start.y;
    state.yaw = scenario.start.heading;
    vehicle::Input input;
    const Vec2 target = scenario.target;
    const double goal_radius_squared = scenario.goal_radius * scenario.goal_radius;
    const double control_dt = static_cast<double>(control_every) * dt;
    const double clearance_cap = scenario.sensors.range;
    const bool noisy_sensors = scenario.sensors.noise_sigma > 0.0;
    const bool want_rays = !sector_rays.empty();
    const LocalisationSetup& loc = scenario.localisation;

    control::NavigationCommand command;
    const vehicle::Ground* ground = &ground_under({state.x, state.y});
    controller->reset(control::measure(state, 0.0, ground->mu));
    navigator->evaluator().reset();
    double min_clearance = clearance_cap;
    double clearance = clearance_cap;
    double center_sum_squares = 0.0;
    double jerk_sum_squares = 0.0, yaw_accel_sum_squares = 0.0;
    long jerk_samples = 0, yaw_accel_samples = 0;
    double previous_u = 0.0, previous_r = 0.0, previous_accel = 0.0;
    long control_samples = 0;
    long navigation_count = 0;
    long stuck_samples = 0;
    int last_contact_count = 0;
    bool touched_since_control = false;  // a contact since the last controller update
    vehicle::Outputs outputs;

    auto record_row = [&](long k) {
      const double t = static_cast<double>(k) * dt;
      const auto& right = outputs.wheels[vehicle::kRight];
      const auto& left = outputs.wheels[vehicle::kLeft];
      TraceRow row;
      row.t = t;
      row.x = state.x, row.y = state.y, row.yaw = state.yaw;
      row.speed = state.u, row.lateral_speed = state.v, row.yaw_rate = state.r;
      row.omega_right = state.omega_right, row.omega_left = state.omega_left;
      row.omega_cmd_right = input.omega_right, row.omega_cmd_left = input.omega_left;
      row.slip_right = right.slip_ratio, row.slip_left = left.slip_ratio;
      row.slip_angle_right = right.slip_angle, row.slip_angle_left = left.slip_angle;
      row.fx_right = right.fx, row.fx_left = left.fx;
      row.fy_right = right.fy, row.fy_left = left.fy;
      row.fz_right = right.fz, row.fz_left = left.fz;
      row.speed_ref = command.speed, row.yaw_rate_ref = command.yaw_rate;
      row.goal_x = navigator->goal().x, row.goal_y = navigator->goal().y;
      row.nav_state = navigator->mode();
      row.mu = ground->mu;
      row.mu_estimate = controller->mu_estimate();
      row.clearance = clearance;
      row.contacts = last_contact_count;
      if (result.trace.size() < result.trace.capacity()) {
        result.trace.push_back(row);
        for (double value : navigator->inputs()) result.trace_inputs.push_back(value);
      }
    };

    EndReason end = EndReason::TimeLimit;
    long k = 0;
    for (;; ++k) {
      const double t = static_cast<double>(k) * dt;
      const Pose2 pose{state.x, state.y, state.yaw};
      const bool navigation_step = k % navigation_every == 0;
      const bool control_step = k % control_every == 0;

      if (navigation_step) {
        // Half a physics step of slack: k * dt lands just above the decimal time of many
        // steps (0.35 is step 350 at 0.350000000000000033), and T written as trace.csv prints a
        // step's time must select that step, not the one before.
        if (t > options.stop_at + 0.5 * dt) {
          end = EndReason::Stopped;
          break;
        }
        // The navigator sees the world through its sensors and itself through localisation.
        // The rays are cast once: the navigator gets the noisy readings, the centre-deviation
        // metric the true ones (add_noise draws the deviates a noisy read would).
        sectors->read(pose, sector_truth);
        if (want_rays) sectors->read_rays(pose, sector_rays);
        if (noisy_sensors)
          sectors->add_noise(sector_truth, scenario.sensors.noise_sigma, sensor_noise, sector_readings,
                             sector_rays);
        else
          for (std::size_t i = 0; i < sector_truth.size(); ++i) sector_readings[i] = sector_truth[i].distance;
        std::span<const nav::RayReading> scan_readings;
        if (scanner && navigator->scan_due(t)) {
          scanner->read(pose, scan, &scan_noise);
          scan_readings = scan;
        }
        Pose2 measured = pose;
        measured.x += localisation_noise.normal(loc.position_sigma);
        measured.y += localisation_noise.normal(loc.position_sigma);
        measured.heading += localisation_noise.normal(loc.heading_sigma);
        const double measured_speed = state.u + localisation_noise.normal(loc.speed_sigma);
        nav::Observation observation;
        observation.time = t;
        observation.pose = {measured.x, measured.y, measured.heading};
        observation.forward_speed = measured_speed;
        observation.lateral_speed = state.v;
        observation.yaw_rate = state.r;
        observation.sectors = sector_readings;
        observation.sector_rays = sector_rays;
        observation.scan = scan_readings;
        const nav::Command next = navigator->step(observation);
        command.speed = next.speed;
        command.yaw_rate = next.yaw_rate;
        if (navigator->undefined()) ++m.navigator_undefined;
        if (navigator->unreachable()) {
          end = EndReason::Unreachable;
          break;
        }

        std::span<const SectorReading> truth = sector_truth;
        if (!side_sectors_shared) {
          metric_sectors->read(pose, metric_truth);
          truth = metric_truth;
        }
        const SectorReading& left_truth = truth[left_sector];
        const SectorReading& right_truth = truth[right_sector];
        // Centre of the corridor: from the side clearances, where both walls are in range.
        if (left_truth.seen && right_truth.seen) {
          const double deviation = 0.5 * (left_truth.distance - right_truth.distance);
          center_sum_squares += deviation * deviation;
          ++m.center_deviation_samples;
          for (std::size_t i = 0; i < options.regions.size(); ++i)
            if (inside(options.regions[i].box, pose.position())) {
              region_sum_squares[i] += deviation * deviation;
              ++m.regions[i].samples;
            }
        }

        // No progress over the window: stuck.
        if (!stuck_ring.empty() && navigation_count % stuck_every == 0) {
          const std::size_t size = stuck_ring.size();
          stuck_ring[static_cast<std::size_t>(stuck_samples) % size] = pose.position();
          if (stuck_samples >= stuck_span) {
            const Vec2 before = stuck_ring[static_cast<std::size_t>(stuck_samples - stuck_span) % size];
            if (length(pose.position() - before) < scenario.stuck.min_displacement) {
              end = EndReason::Stuck;
              break;
            }
          }
          ++stuck_samples;
        }
      }

      if (control_step) {
        // The bumper: whether the robot touched something since the previous update (the
        // friction estimator ignores those samples, docs/control.md).
        input = controller->update(control::measure(state, t, ground->mu, touched_since_control), command,
                                   k == 0 ? control::kControlPeriod : control_dt);
        touched_since_control = false;
      }
      const bool tracing = navigation_step && options.record_trace && navigation_count % trace_every == 0;
      if (control_step || tracing) {
        outputs = vehicle::evaluate(params, state, input, *ground);
        if (!outputs_finite(outputs)) {
          end = EndReason::Diverged;
          m.diverged_time_s = t;
          m.diverged_variable = non_finite_outputs_variable(params, state, input, *ground, dt);
          break;
        }
      }

      if (control_step) {
        // Smoothness, slip, motor work and clearance, sampled every control period.
        if (control_samples >= 1) {
          const double accel = (state.u - previous_u) / control_dt;
          const double yaw_accel = (state.r - previous_r) / control_dt;
          yaw_accel_sum_squares += yaw_accel * yaw_accel;
          ++yaw_accel_samples;
          if (control_samples >= 2) {
            const double jerk = (accel - previous_accel) / control_dt;
            jerk_sum_squares += jerk * jerk;
            ++jerk_samples;
          }
          previous_accel = accel;
        }
        previous_u = state.u;
        previous_r = state.r;
        ++control_samples;
        double power = 0.0;
        for (const auto& wheel : outputs.wheels) {
          m.max_slip_ratio = std::max(m.max_slip_ratio, std::abs(wheel.slip_ratio));
        }
        power += std::max(0.0, outputs.wheels[vehicle::kRight].motor_torque * state.omega_right);
        power += std::max(0.0, outputs.wheels[vehicle::kLeft].motor_torque * state.omega_left);
        m.energy_j += power * control_dt;
        clearance = world.clearance(pose, footprint, clearance_cap, clearance_query.near(pose.position()));
        min_clearance = std::min(min_clearance, clearance);
      }

      if (navigation_step) {
        if (tracing) record_row(k);
        ++navigation_count;
      }

      if (k >= step_limit) break;

      // Physics.
      const Vec2 before{state.x, state.y};
      const double yaw_before = state.yaw;
      if (vehicle::step(params, state, input, *ground, dt, integrator) != vehicle::StepStatus::ok) {
        end = EndReason::Diverged;
        m.diverged_time_s = t;
        m.diverged_variable = non_finite_variable(params, state, input, *ground, dt);
        break;
      }
      // Finite but beyond what a wheeled robot can do: the integration ran away.
      if (const char* runaway = vehicle::beyond_physical_bounds(params, state)) {
        end = EndReason::Diverged;
        m.diverged_time_s = t;
        m.diverged_variable = std::string(runaway) + " beyond its physical bound";
        break;
      }
      m.max_speed_mps = std::max(m.max_speed_mps, std::abs(state.u));

      // Contacts with the world: the impact response of the vehicle model, one contact point
      // after the other; each position correction reduces the depth left at the others.
      const Pose2 moved{state.x, state.y, state.yaw};
      world.contacts(moved, footprint, contact_query.near(moved.position()), contacts);
      last_contact_count = static_cast<int>(contacts.size());
      if (!contacts.empty()) {
        touched_since_control = true;
        const double t_next = static_cast<double>(k + 1) * dt;
        // One step's motion can press the footprint into the world by at most the distance its
        // farthest point moved (plus what the last correction left). A deeper overlap did not
        // come from driving: pushing the robot out would teleport it (a start inside a solid
        // gave 75 000 m/s). A fault, not a collision.
        const double swept = length(Vec2{state.x, state.y} - before) +
                             std::abs(state.yaw - yaw_before) * footprint.bounding_radius();
        const double deepest_possible = 2.0 * swept + params.penetration_tolerance;
        bool teleport = false;
        for (const Contact& c : contacts) teleport = teleport || c.depth > deepest_possible;
        if (teleport) {
          end = EndReason::Diverged;
          m.diverged_time_s = t_next;
          m.diverged_variable = "impact: an overlap deeper than one step's motion";
          break;
        }
        Vec2 shift{0.0, 0.0};
        for (const Contact& c : contacts) {
          m.max_penetration_m = std::max(m.max_penetration_m, c.depth);
          const double depth = std::max(0.0, c.depth - dot(shift, c.normal));
          const Vec2 at{state.x, state.y};
          vehicle::apply_impact(params, state, {{c.point.x, c.point.y}, {c.normal.x, c.normal.y}, depth});
          shift = shift + Vec2{state.x - at.x, state.y - at.y};
          double& last = last_contact_time[c.body];
          if (t_next - last > kCollisionGap) {
            ++m.collisions;
            if (result.collision_events.size() < kMaxCollisionEvents)
              result.collision_events.push_back({t_next, c.point, c.body});
          }
          last = t_next;
        }
        min_clearance = 0.0;
        clearance = 0.0;
        if (!vehicle::is_finite(state)) {
          end = EndReason::Diverged;
          m.diverged_time_s = t_next;
          m.diverged_variable = "impact";
          break;
        }
      }
      m.path_length_m += length(Vec2{state.x, state.y} - before);
      if (!zone_grounds.empty()) ground = &ground_under({state.x, state.y});

      const Vec2 to_target = target - Vec2{state.x, state.y};
      if (dot(to_target, to_target) <= goal_radius_squared) {
        ++k;
        end = EndReason::GoalReached;
        break;
      }
    }

    const double end_time = static_cast<double>(k) * dt;
    if (options.record_trace && end != EndReason::Diverged &&
        (result.trace.empty() || result.trace.back().t < end_time)) {
      outputs = vehicle::evaluate(params, state, input, *ground);
      if (outputs_finite(outputs)) record_row(k);
    }

    m.end_reason = end;
    m.reached_goal = end == EndReason::GoalReached;
    m.sim_time_s = end_time;
    if (m.reached_goal) m.trip_time_s = end_time;
    m.final_distance_to_target_m = length(target - Vec2{state.x, state.y});
    m.mean_speed_mps = end_time > 0.0 ? m.path_length_m / end_time : 0.0;
    m.min_clearance_m = min_clearance;
    if (m.center_deviation_samples > 0)
      m.rms_center_deviation_m =
          std::sqrt(center_sum_squares / static_cast<double>(m.center_deviation_samples));
    for (std::size_t i = 0; i < m.regions.size(); ++i)
      if (m.regions[i].samples > 0)
        m.regions[i].rms_center_deviation_m =
            std::sqrt(region_sum_squares[i] / static_cast<double>(m.regions[i].samples));
    m.rms_jerk = jerk_samples > 0 ? std::sqrt(jerk_sum_squares / static_cast<double>(jerk_samples)) : 0.0;
    m.rms_yaw_accel = yaw_accel_samples > 0
                          ? std::sqrt(yaw_accel_sum_squares / static_cast<double>(yaw_accel_samples))
                          : 0.0;
    m.controller_faults = controller->numeric_faults();
    const nav::NavigatorStats stats = navigator->stats();
    m.replans = stats.replans;
    m.planning_cpu_s = stats.planning_cpu_s;
    m.mapping_cpu_s = stats.mapping_cpu_s;
    m.recoveries = stats.recoveries;
    m.map_cells_known = stats.map_cells_known;
    m.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    m.real_time_factor = m.wall_time_s > 0.0 ? end_time / m.wall_time_s : 0.0;
    m.cpu_time_s = thread_cpu_seconds() - cpu_start;
  }
};

Simulation::Simulation(const RunSetup& setup, RunOptions options) {
  if (setup.scenario == nullptr || setup.world == nullptr || setup.vehicle == nullptr ||
      setup.navigator == nullptr || setup.navigation == nullptr)
    throw std::invalid_argument(
        "a run needs a scenario, a world, the vehicle parameters, a navigator and its rulebase's evaluator");
  impl_ = std::make_unique<Impl>(setup, std::move(options));
}

Simulation::~Simulation() = default;

const RunResult& Simulation::run() {
  if (!impl_->done) {
    impl_->run();
    // After the run's clocks stopped: the snapshot allocates, and only traced runs want it.
    if (impl_->options.record_trace) impl_->result.map = impl_->navigator->snapshot();
    impl_->done = true;
  }
  return impl_->result;
}

const nav::NavigatorState& Simulation::navigator_state() const { return *impl_->navigator; }

RunResult Simulation::take_result() {
  run();
  return std::move(impl_->result);
}

RunResult run(const RunSetup& setup, const RunOptions& options) {
  Simulation simulation(setup, options);
  return simulation.take_result();  // moved: a result with a full trace is up to 30 MB
}

}  // namespace fuzzynav::sim
