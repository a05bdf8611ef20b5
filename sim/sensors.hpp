// SPDX-License-Identifier: GPL-3.0-or-later
// The range sensors: the robot's four sectors of the paper (Sec. 3, Fig. 4: front, back, right,
// left), and the sensors a navigator declares (nav/navigator.hpp), simulated against the world:
// any number of sectors and an optional planar scanning range finder.
//
// Sectors are read by one implementation (SectorArray): the paper's four sectors (RangeSensors)
// are a SectorArray of four, so a navigator that declares them reads exactly what the paper's
// adapter read (the same rays, the same arithmetic, the same noise draws in sector order). For
// the map, a sector can also report each ray on its own, cast to the sector's full range. The
// scanner is a polar sweep: each primitive near the robot is projected onto the rays its angular
// extent covers, so a scan costs about (rays + primitives) intersections rather than their
// product. None of them allocates after construction (the step loop calls them).
#pragma once

#include <array>
#include <span>
#include <vector>

#include "nav/navigator.hpp"
#include "nav/state.hpp"
#include "sim/geometry.hpp"
#include "sim/random.hpp"
#include "sim/scenario.hpp"
#include "sim/world.hpp"

namespace fuzzynav::sim {

enum class Sector { Front = 0, Back = 1, Right = 2, Left = 3 };
inline constexpr std::size_t kSectorCount = 4;
// Each sector's centre direction relative to the heading (rad, counter-clockwise).
inline constexpr std::array<double, kSectorCount> kSectorCentres{
    0.0, std::numbers::pi, -0.5 * std::numbers::pi, 0.5 * std::numbers::pi};

struct SectorReading {
  double distance = 0.0;  // m from the footprint's edge, with noise; `nothing_seen` if !seen
  bool seen = false;      // something within range
  Vec2 hit;               // world point of the nearest hit (when seen), for plots
};

struct RangeReadings {
  std::array<SectorReading, kSectorCount> sectors;
  const SectorReading& operator[](Sector s) const { return sectors[static_cast<std::size_t>(s)]; }
  double front() const { return (*this)[Sector::Front].distance; }
  double back() const { return (*this)[Sector::Back].distance; }
  double right() const { return (*this)[Sector::Right].distance; }
  double left() const { return (*this)[Sector::Left].distance; }
};

// The body-frame directions of one sector's rays: `rays` directions spread evenly over the cone
// centred on `centre`, its two edges included (one ray: the centre only).
std::vector<double> sector_ray_angles(double centre, double cone_width, int rays);

class SectorArray {
 public:
  SectorArray(const World& world, std::span<const nav::SectorGeometry> sectors, const Footprint& footprint);

  std::size_t size() const { return sectors_.size(); }
  std::size_t ray_count() const { return ray_count_; }
  long index_queries() const { return local_.refreshes(); }
  const nav::SectorGeometry& geometry(std::size_t sector) const { return sectors_[sector]; }

  // The noise-free readings at `pose`, one per sector, as RangeSensors::read gives them.
  void read(const Pose2& pose, std::span<SectorReading> out);
  // Every ray on its own (ray_count() of them, sector by sector): the distance from the
  // reference point to its hit within the sector's range (body-frame angles).
  void read_rays(const Pose2& pose, std::span<nav::RayReading> out);
  // The readings with noise: per sector in order one deviate of `sigma` (none when sigma is 0),
  // added to a seen sector's distance and clamped to [0, range], as RangeSensors::add_noise;
  // the same deviate is added to the sector's rays that hit (for the map).
  void add_noise(std::span<const SectorReading> truth, double sigma, Random& noise, std::span<double> noisy,
                 std::span<nav::RayReading> rays) const;

 private:
  struct Ray {
    Vec2 direction;  // body frame, unit
    double angle = 0.0;
    double edge = 0.0;  // reference point to the footprint's edge
  };
  const World* world_;
  std::vector<nav::SectorGeometry> sectors_;
  std::vector<std::vector<Ray>> rays_;
  std::size_t ray_count_ = 0;
  LocalQuery local_;
};

class Scanner {
 public:
  Scanner(const World& world, const nav::ScannerSpec& spec);

  std::size_t ray_count() const { return angles_.size(); }
  // The body-frame angle of each ray: over the field of view centred on the heading, both edges
  // included; over a full circle, evenly spaced from -pi (no duplicate ray).
  std::span<const double> angles() const { return angles_; }

  // One scan at `pose` (the scanner at the reference point). With `noise` and a noise sigma,
  // each ray draws one deviate (hit or not, so the stream does not depend on the world), added
  // to a hit's distance (kept >= 0).
  void read(const Pose2& pose, std::span<nav::RayReading> out, Random* noise);

 private:
  // The rays whose body angle lies in [start_angle, start_angle + extent] - heading (world
  // angles; ch, sh: the heading's cosine and sine), each intersected with the primitive.
  void cover(double start_angle, double extent, Vec2 origin, double heading, double ch, double sh,
             std::uint32_t primitive, std::span<nav::RayReading> out);

  const World* world_;
  nav::ScannerSpec spec_;
  std::vector<double> angles_;
  std::vector<Vec2> directions_;  // unit vectors of angles_, body frame
  bool full_circle_ = false;
  double first_ = 0.0;    // body angle of ray 0
  double spacing_ = 0.0;  // between rays
  LocalQuery local_;
};

// The sensors of one run. Each ray starts at the robot's reference point; its reading is the
// distance from the footprint's edge to the nearest hit along it (0 if the hit is inside the
// footprint), kept when it is within `range`. A sector reports its smallest reading, plus
// Gaussian noise of `noise_sigma` clamped to [0, range], or `nothing_seen`.
class RangeSensors {
 public:
  RangeSensors(const World& world, const SensorSetup& setup, const Footprint& footprint);

  // Reads the four sectors at `pose`. With noise, draws four deviates from `noise` per call
  // (whether or not a sector sees anything), so the stream does not depend on the world.
  RangeReadings read(const Pose2& pose, Random* noise = nullptr);
  // `truth` (read without noise) as read(pose, &noise) gives it: the same four deviates drawn in
  // sector order, a seen sector's distance plus its deviate clamped to [0, range]. Lets a caller
  // that needs both the true and the noisy readings cast the rays once.
  RangeReadings add_noise(const RangeReadings& truth, Random& noise) const;

  const SensorSetup& setup() const { return setup_; }
  long index_queries() const { return sectors_.index_queries(); }

 private:
  SensorSetup setup_;
  SectorArray sectors_;
};

}  // namespace fuzzynav::sim
