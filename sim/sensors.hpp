// The robot's four range-sensor sectors (paper Sec. 3, Fig. 4: front, back, right, left).
#pragma once

#include <array>
#include <vector>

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
  long index_queries() const { return local_.refreshes(); }

 private:
  struct Ray {
    Vec2 direction;     // body frame, unit
    double edge = 0.0;  // distance from the reference point to the footprint's edge
  };
  const World* world_;
  SensorSetup setup_;
  std::array<std::vector<Ray>, kSectorCount> rays_;
  LocalQuery local_;
};

}  // namespace fuzzynav::sim
