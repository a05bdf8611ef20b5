#include "sim/sensors.hpp"

#include <algorithm>

namespace fuzzynav::sim {

std::vector<double> sector_ray_angles(double centre, double cone_width, int rays) {
  std::vector<double> angles;
  if (rays <= 1) return {centre};
  for (int i = 0; i < rays; ++i) angles.push_back(centre - 0.5 * cone_width + cone_width * i / (rays - 1));
  return angles;
}

namespace {
double longest_reach(const Footprint& footprint, const SensorSetup& setup) {
  return footprint.bounding_radius() + setup.range;
}
}  // namespace

RangeSensors::RangeSensors(const World& world, const SensorSetup& setup, const Footprint& footprint)
    // The R-tree is asked again only after the robot moved 0.25 m: a tenth of the rays' reach
    // in extra candidates, against one query per ~5 navigation periods at 1 m/s.
    : world_(&world), setup_(setup), local_(world, longest_reach(footprint, setup), 0.25) {
  for (std::size_t s = 0; s < kSectorCount; ++s)
    for (double angle : sector_ray_angles(kSectorCentres[s], setup.cone_width, setup.rays_per_sector))
      rays_[s].push_back({unit_vector(angle), footprint_extent(footprint, angle)});
}

RangeReadings RangeSensors::add_noise(const RangeReadings& truth, Random& noise) const {
  RangeReadings readings = truth;
  for (SectorReading& reading : readings.sectors) {
    const double deviate = noise.normal(setup_.noise_sigma);
    if (reading.seen) reading.distance = std::clamp(reading.distance + deviate, 0.0, setup_.range);
  }
  return readings;
}

RangeReadings RangeSensors::read(const Pose2& pose, Random* noise) {
  if (noise != nullptr) return add_noise(read(pose, nullptr), *noise);
  const std::span<const std::uint32_t> candidates = local_.near(pose.position());
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  RangeReadings readings;
  for (std::size_t sector = 0; sector < kSectorCount; ++sector) {
    SectorReading& reading = readings.sectors[sector];
    double nearest = setup_.range;
    for (const Ray& ray : rays_[sector]) {
      const Vec2 direction{c * ray.direction.x - s * ray.direction.y,
                           s * ray.direction.x + c * ray.direction.y};
      const std::optional<RayHit> hit =
          world_->cast_ray(pose.position(), direction, ray.edge + nearest, candidates);
      if (!hit) continue;
      const double distance = std::max(0.0, hit->distance - ray.edge);
      if (distance <= nearest) {
        nearest = distance;
        reading.seen = true;
        reading.hit = hit->point;
      }
    }
    reading.distance = reading.seen ? nearest : setup_.nothing_seen;  // nearest is within [0, range]
  }
  return readings;
}

}  // namespace fuzzynav::sim
