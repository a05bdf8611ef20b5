// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav drive: run the vehicle model from rest, open loop (constant wheel speeds) or closed
// loop (a controller tracking a constant speed and yaw rate), and write DIR/trace.csv.
//
// A numeric fault (a non-finite state, input or tire force) ends the drive as it ends a run
// (sim/run.hpp, "diverged"): the trace holds the rows up to the last finite state, the error
// line names the time and the variable in sim's words, and the exit status is 1.
#include <CLI/App.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "control/controller.hpp"
#include "dsl/diagnostic.hpp"
#include "report/plot.hpp"
#include "sim/output.hpp"
#include "sim/run.hpp"
#include "vehicle/model.hpp"
#include "vehicle/params_json.hpp"

namespace fuzzynav::app {
namespace {

constexpr double kRowInterval = 0.01;  // s: one trace row per 10 ms

struct DriveOptions {
  std::string vehicle;
  std::string wheels;
  std::string controller;
  std::string reference;
  double time = 10.0;
  std::optional<double> mu;
  std::string slope;
  std::optional<double> dt;
  std::string integrator;
  std::string out;
  std::string plot;
  bool true_mu = false;
};

// "A,B" -> two numbers; anything else is a usage error naming the flag.
std::pair<double, double> parse_pair(const std::string& text, const std::string& flag) {
  const std::size_t comma = text.find(',');
  auto number = [&](const std::string& part) {
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size())
      throw UsageError{flag + " expects two numbers A,B; got '" + text + "'"};
    return value;
  };
  if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos)
    throw UsageError{flag + " expects two numbers A,B; got '" + text + "'"};
  return {number(text.substr(0, comma)), number(text.substr(comma + 1))};
}

// A flag value that parses but is out of range: a usage error (exit 2), as in every command.
void require(bool condition, const std::string& message) {
  if (!condition) throw UsageError{message};
}

struct Run {
  struct Row {
    double t, x, y, yaw, speed, lateral_speed, yaw_rate, omega_right, omega_left;
    double slip_right, slip_left, fx_right, fx_left, fy_right, fy_left, fz_right, fz_left;
    double speed_ref, yaw_rate_ref, mu_estimate;
  };
  std::vector<Row> rows;
  vehicle::State final_state;  // the last finite state
  double final_time = 0.0;     // s, the time of final_state
  // Set when a step (or the model's forces at a trace row) was not finite: the drive stopped
  // at diverged_time_s with final_state the state there (finite).
  std::optional<double> diverged_time_s;
  std::string diverged_variable;  // sim::non_finite_variable's name, e.g. "u", "input.omega_right"
  bool runaway = false;           // finite, but beyond vehicle::beyond_physical_bounds
  long steps = 0;
  long controller_faults = 0;
  double wall_seconds = 0.0;
};

// Simulates from rest. `controller` null: open loop with `wheels`; else closed loop.
Run simulate(const vehicle::Params& params, const vehicle::Ground& ground, double duration, double dt,
             vehicle::Integrator integrator, const vehicle::Input& wheels, control::Controller* controller,
             const control::NavigationCommand& reference) {
  Run run;
  const long steps = std::lround(duration / dt);
  const long control_every = std::max(1L, std::lround(control::kControlPeriod / dt));
  run.rows.reserve(static_cast<std::size_t>(duration / kRowInterval) + 2);
  vehicle::State state;
  vehicle::Input input = wheels;
  const bool closed = controller != nullptr;
  if (closed) controller->reset(control::measure(state, 0.0, ground.mu));
  double next_row = 0.0;
  double last_control_time = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    if (closed && k % control_every == 0) {
      const double since = k == 0 ? control::kControlPeriod : t - last_control_time;
      input = controller->update(control::measure(state, t, ground.mu), reference, since);
      last_control_time = t;
    }
    run.final_time = t;
    if (t >= next_row - 1e-9 * dt) {
      const vehicle::Outputs o = vehicle::evaluate(params, state, input, ground);
      if (!sim::outputs_finite(o)) {
        run.diverged_time_s = t;
        run.diverged_variable = sim::non_finite_outputs_variable(params, state, input, ground, dt);
        break;
      }
      const auto& right = o.wheels[vehicle::kRight];
      const auto& left = o.wheels[vehicle::kLeft];
      run.rows.push_back({t,
                          state.x,
                          state.y,
                          state.yaw,
                          state.u,
                          state.v,
                          state.r,
                          state.omega_right,
                          state.omega_left,
                          right.slip_ratio,
                          left.slip_ratio,
                          right.fx,
                          left.fx,
                          right.fy,
                          left.fy,
                          right.fz,
                          left.fz,
                          reference.speed,
                          reference.yaw_rate,
                          closed ? controller->mu_estimate() : std::nan("")});
      next_row += kRowInterval;
    }
    if (k == steps) break;
    // On a fault step() leaves `state` as it was: the last finite state.
    if (vehicle::step(params, state, input, ground, dt, integrator) != vehicle::StepStatus::ok) {
      run.diverged_time_s = t;
      run.diverged_variable = sim::non_finite_variable(params, state, input, ground, dt);
      break;
    }
    ++run.steps;
    // Finite but beyond what a wheeled robot can do (vehicle::kMaxPlausibleSpeed, ...).
    if (const char* runaway = vehicle::beyond_physical_bounds(params, state)) {
      run.diverged_time_s = t + dt;
      run.diverged_variable = runaway;
      run.runaway = true;
      break;
    }
  }
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.final_state = state;
  run.controller_faults = closed ? controller->numeric_faults() : 0;
  return run;
}

void write_trace(const std::string& path, const Run& run, bool closed) {
  sim::AtomicFile file(path);
  std::ostream& out = file.stream();
  out << "t,x,y,yaw,speed,lateral_speed,yaw_rate,omega_right,omega_left,slip_right,slip_left,fx_right,fx_"
         "left,"
         "fy_right,fy_left,fz_right,fz_left";
  if (closed) out << ",speed_ref,yaw_rate_ref,mu_estimate";
  out << "\n";
  char line[512];
  for (const Run::Row& r : run.rows) {
    int n = std::snprintf(
        line, sizeof line,
        "%.3f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", r.t, r.x, r.y,
        r.yaw, r.speed, r.lateral_speed, r.yaw_rate, r.omega_right, r.omega_left, r.slip_right, r.slip_left,
        r.fx_right, r.fx_left, r.fy_right, r.fy_left, r.fz_right, r.fz_left);
    out.write(line, n);
    if (closed) {
      n = std::snprintf(line, sizeof line, ",%.9g,%.9g,%.9g", r.speed_ref, r.yaw_rate_ref, r.mu_estimate);
      out.write(line, n);
    }
    out << '\n';
  }
  file.commit();
}

// Speed and yaw rate of both controllers against the reference, two panels (report/plot.hpp).
std::string response_plot(const Run& kinematic, const Run& dynamic,
                          const control::NavigationCommand& reference, double mu) {
  const double t_end = kinematic.rows.empty() ? 1.0 : kinematic.rows.back().t;
  auto chart = [&](bool speed) {
    report::LineChart c;
    c.title = speed ? "Speed" : "Yaw rate";
    c.x = {"time", "s", report::Range{0.0, t_end}};
    c.y = {speed ? "speed" : "yaw rate", speed ? "m/s" : "rad/s", std::nullopt};
    const double target = speed ? reference.speed : reference.yaw_rate;
    c.series.push_back(
        {"reference", {{0.0, target}, {t_end, target}}, "#2ca02c", 1.2, report::LineStyle::Dashed});
    const Run* runs[2] = {&kinematic, &dynamic};
    const char* names[2] = {"kinematic", "dynamic"};
    const char* colours[2] = {"#d62728", "#1f77b4"};
    for (int i = 0; i < 2; ++i) {
      report::Series s{names[i], {}, colours[i], 1.8, report::LineStyle::Solid};
      s.points.reserve(runs[i]->rows.size());
      for (const Run::Row& r : runs[i]->rows) s.points.emplace_back(r.t, speed ? r.speed : r.yaw_rate);
      c.series.push_back(std::move(s));
    }
    return c;
  };
  return report::render_svg_grid({chart(true), chart(false)}, 1, report::Size{720.0, 300.0},
                                 "Step to " + number_text(reference.speed) + " m/s, " +
                                     number_text(reference.yaw_rate) + " rad/s at mu = " + number_text(mu) +
                                     " (fuzzynav drive)");
}

int run_drive(const DriveOptions& o) {
  const bool open_loop = !o.wheels.empty();
  const bool closed_loop = !o.controller.empty();
  if (open_loop == closed_loop)
    throw UsageError{"give either --wheels W_RIGHT,W_LEFT or --controller NAME --ref SPEED,YAWRATE"};
  if (closed_loop && o.reference.empty()) throw UsageError{"--controller needs --ref SPEED,YAWRATE"};
  if (open_loop && !o.reference.empty()) throw UsageError{"--ref goes with --controller, not with --wheels"};
  if (!o.plot.empty() && !closed_loop) throw UsageError{"--plot goes with --controller"};
  if (o.true_mu && !closed_loop) throw UsageError{"--true-mu goes with --controller"};
  vehicle::Input wheels;
  if (open_loop) std::tie(wheels.omega_right, wheels.omega_left) = parse_pair(o.wheels, "--wheels");
  control::NavigationCommand reference;
  if (closed_loop) std::tie(reference.speed, reference.yaw_rate) = parse_pair(o.reference, "--ref");
  double slope_x_deg = 0.0, slope_y_deg = 0.0;
  if (!o.slope.empty()) std::tie(slope_x_deg, slope_y_deg) = parse_pair(o.slope, "--slope");

  // Every flag is checked before any file is read: a usage error must not depend on the files.
  if (o.mu) check_mu(*o.mu);
  if (!o.integrator.empty()) check_integrator(o.integrator);

  const vehicle::ParamsLoad load = vehicle::load_params_file(o.vehicle);
  if (!load.ok()) {
    std::cerr << dsl::format(load.diagnostics);
    return kFailure;
  }
  const vehicle::Params& params = *load.params;
  vehicle::Integrator integrator = params.integrator;  // "vehicle": the file's own
  if (!o.integrator.empty() && o.integrator != "vehicle") vehicle::parse_integrator(o.integrator, integrator);

  // Values that parse but make no physical sense: usage errors naming the flag.
  const double dt = o.dt.value_or(params.time_step);
  // The scenario format's own limits for a physics step (sim::kMinPhysicsStep): --dt 1e-19
  // overflowed the step count, 1e-9 would run for an hour. With a controller, at most its period.
  const double max_dt = closed_loop ? control::kControlPeriod : sim::kMaxPhysicsStep;
  require(std::isfinite(dt) && dt >= sim::kMinPhysicsStep && dt <= max_dt,
          "--dt must be in [" + number_text(sim::kMinPhysicsStep) + ", " + number_text(max_dt) + "] s" +
              (closed_loop ? " (at most the controller's period)" : "") + ", got " + number_text(dt));
  // The trace is held in memory (a row per 10 ms): an hour is 360,000 rows.
  require(std::isfinite(o.time) && o.time >= 0.0 && o.time <= 3600.0,
          "--time must be in [0, 3600] s, got " + number_text(o.time));
  vehicle::Ground ground = vehicle::nominal_ground(params);
  if (o.mu) {
    check_mu(*o.mu);
    ground.mu = *o.mu;
  }
  require(std::isfinite(slope_x_deg) && std::isfinite(slope_y_deg) && std::abs(slope_x_deg) < 60.0 &&
              std::abs(slope_y_deg) < 60.0,
          "--slope angles must be finite degrees below 60 in magnitude, got " + o.slope);
  ground.slope_x = slope_x_deg * std::numbers::pi / 180.0;
  ground.slope_y = slope_y_deg * std::numbers::pi / 180.0;
  require(std::isfinite(wheels.omega_right) && std::isfinite(wheels.omega_left) &&
              std::abs(wheels.omega_right) <= 1000.0 && std::abs(wheels.omega_left) <= 1000.0,
          "--wheels must be finite wheel speeds within +-1000 rad/s, got " + o.wheels);
  require(std::isfinite(reference.speed) && std::isfinite(reference.yaw_rate) &&
              std::abs(reference.speed) <= 10.0 && std::abs(reference.yaw_rate) <= 20.0,
          "--ref must be a finite speed within +-10 m/s and yaw rate within +-20 rad/s, got " + o.reference);

  std::unique_ptr<control::Controller> controller;
  if (closed_loop) {
    try {
      control::ControllerOptions options;
      options.initial_mu = params.nominal_friction;
      if (o.true_mu) options.friction = control::FrictionSource::ground_truth;
      controller = control::make_controller(o.controller, params, options);
    } catch (const std::invalid_argument& e) {
      throw UsageError{std::string("--controller: ") + e.what()};
    }
  }

  sim::ensure_directory(o.out);
  const Run run = simulate(params, ground, o.time, dt, integrator, wheels, controller.get(), reference);
  const std::string trace = (std::filesystem::path(o.out) / "trace.csv").string();
  std::string plot_note;
  if (!o.plot.empty()) {
    control::ControllerOptions options;
    options.initial_mu = params.nominal_friction;
    if (o.true_mu) options.friction = control::FrictionSource::ground_truth;
    auto kinematic = control::make_controller("kinematic", params, options);
    auto dynamic = control::make_controller("dynamic", params, options);
    const Run k = simulate(params, ground, o.time, dt, integrator, wheels, kinematic.get(), reference);
    const Run d = simulate(params, ground, o.time, dt, integrator, wheels, dynamic.get(), reference);
    // A controller whose run diverged is drawn up to its last finite state (the plot says so).
    write_output(o.plot, response_plot(k, d, reference, ground.mu));  // "-": stdout
    plot_note = "; plot: " + o.plot;
    for (const auto& [name, r] : {std::pair{"kinematic", &k}, std::pair{"dynamic", &d}})
      if (r->diverged_time_s)
        plot_note +=
            " (" + std::string(name) + " diverged at t = " + number_text(*r->diverged_time_s) + " s)";
  }
  write_trace(trace, run, closed_loop);

  const vehicle::State& s = run.final_state;
  const double driven = run.diverged_time_s ? run.final_time : o.time;  // s
  std::printf("drive: %s, %s, %g s at dt = %g s (%s): %ld steps in %.1f ms (real-time factor %.0f)\n",
              o.vehicle.c_str(), closed_loop ? ("controller " + o.controller).c_str() : "open loop", driven,
              dt, std::string(vehicle::name_of(integrator)).c_str(), run.steps, 1e3 * run.wall_seconds,
              run.wall_seconds > 0.0 ? driven / run.wall_seconds : 0.0);
  // Before a divergence the state may be huge (1e300 m): %g keeps the line short.
  std::printf(
      run.diverged_time_s
          ? "last finite state: x %.6g m, y %.6g m, yaw %.6g rad, speed %.6g m/s, lateral %.6g m/s, "
            "yaw rate %.6g rad/s, wheels %.6g %.6g rad/s\n"
          : "final: x %.4f m, y %.4f m, yaw %.4f rad, speed %.6f m/s, lateral %.6f m/s, yaw rate %.6f "
            "rad/s, wheels %.4f %.4f rad/s\n",
      s.x, s.y, s.yaw, s.u, s.v, s.r, s.omega_right, s.omega_left);
  if (closed_loop)
    std::printf("mu estimate %.4f (floor mu %g), controller numeric faults %ld\n", controller->mu_estimate(),
                ground.mu, run.controller_faults);
  std::printf("trace: %s (%zu rows)%s\n", trace.c_str(), run.rows.size(), plot_note.c_str());
  if (run.diverged_time_s) {
    keep_outputs_on_failure();  // the trace up to the last finite state is the diagnosis
    std::fflush(stdout);
    std::cerr << "fuzzynav drive: error: the simulation diverged at t = " << number_text(*run.diverged_time_s)
              << " s (" << (run.runaway ? "" : "non-finite ") << run.diverged_variable
              << (run.runaway ? " beyond its physical bound" : "") << "); " << trace
              << " ends at the last finite state (" << run.rows.size()
              << " rows); try a smaller --dt or the other integrator\n";
    return kFailure;
  }
  return kSuccess;
}

const CommandRegistration registration{Command{
    "drive", "Drive the vehicle model from rest (open loop or with a controller) and write a trace", 40,
    [](CLI::App& sub) -> Runner {
      auto o = std::make_shared<DriveOptions>();
      sub.add_option("vehicle", o->vehicle, "Vehicle file (JSON), e.g. scenarios/vehicles/robulab10.json")
          ->required();
      sub.add_option("--wheels", o->wheels,
                     "Open loop: constant commanded wheel speeds W_RIGHT,W_LEFT (rad/s)");
      sub.add_option("--controller", o->controller, "Closed loop: kinematic or dynamic");
      sub.add_option("--ref", o->reference, "Closed loop: constant reference SPEED,YAWRATE (m/s, rad/s)");
      sub.add_option("--time", o->time, "Simulated time in s (default 10)");
      sub.add_option(
          "--mu", o->mu,
          "Floor friction coefficient in " + mu_range_text() + " (default: the vehicle's nominal 0.75)");
      sub.add_option("--slope", o->slope, "Floor inclination GX_DEG,GY_DEG along world X and Y (degrees)");
      sub.add_option("--dt", o->dt, "Physics step in s (default: the vehicle file's, 1 ms)");
      sub.add_option("--integrator", o->integrator, integrator_help() + " (default: vehicle)");
      add_output_option(sub, o->out, "Output directory; writes DIR/trace.csv")->required();
      sub.add_flag("--true-mu", o->true_mu,
                   "Closed loop: give the controller the floor's true mu instead of its estimate (ablation)");
      sub.add_option("--plot", o->plot,
                     "Closed loop: also run both controllers and write an SVG of their speed and yaw rate");
      return [o] { return run_drive(*o); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
