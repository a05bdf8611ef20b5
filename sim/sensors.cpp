// SPDX-License-Identifier: GPL-3.0-or-later
#include "sim/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace fuzzynav::sim {

std::vector<double> sector_ray_angles(double centre, double cone_width, int rays) {
  std::vector<double> angles;
  if (rays <= 1) return {centre};
  for (int i = 0; i < rays; ++i) angles.push_back(centre - 0.5 * cone_width + cone_width * i / (rays - 1));
  return angles;
}

namespace {

double longest_reach(const Footprint& footprint, std::span<const nav::SectorGeometry> sectors) {
  double range = 0.0;
  for (const nav::SectorGeometry& s : sectors) range = std::max(range, s.range);
  return footprint.bounding_radius() + range;
}

}  // namespace

SectorArray::SectorArray(const World& world, std::span<const nav::SectorGeometry> sectors,
                         const Footprint& footprint)
    : world_(&world),
      sectors_(sectors.begin(), sectors.end()),
      // The R-tree is asked again only after the robot moved 0.25 m: a tenth of the rays' reach
      // in extra candidates, against one query per ~5 navigation periods at 1 m/s.
      local_(world, longest_reach(footprint, sectors), 0.25) {
  for (const nav::SectorGeometry& s : sectors_) {
    std::vector<Ray> rays;
    for (double angle : sector_ray_angles(s.centre, s.cone_width, s.rays))
      rays.push_back({unit_vector(angle), angle, footprint_extent(footprint, angle)});
    ray_count_ += rays.size();
    rays_.push_back(std::move(rays));
  }
}

void SectorArray::read(const Pose2& pose, std::span<SectorReading> out) {
  const std::span<const std::uint32_t> candidates = local_.near(pose.position());
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  for (std::size_t sector = 0; sector < sectors_.size(); ++sector) {
    SectorReading& reading = out[sector];
    reading = SectorReading{};
    const double range = sectors_[sector].range;
    double nearest = range;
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
    reading.distance = reading.seen ? nearest : sectors_[sector].nothing_seen;
  }
}

void SectorArray::read_rays(const Pose2& pose, std::span<nav::RayReading> out) {
  const std::span<const std::uint32_t> candidates = local_.near(pose.position());
  const double c = std::cos(pose.heading), s = std::sin(pose.heading);
  std::size_t i = 0;
  for (std::size_t sector = 0; sector < sectors_.size(); ++sector) {
    const double range = sectors_[sector].range;
    for (const Ray& ray : rays_[sector]) {
      const Vec2 direction{c * ray.direction.x - s * ray.direction.y,
                           s * ray.direction.x + c * ray.direction.y};
      const std::optional<RayHit> hit =
          world_->cast_ray(pose.position(), direction, ray.edge + range, candidates);
      out[i++] = hit ? nav::RayReading{ray.angle, hit->distance, true}
                     : nav::RayReading{ray.angle, ray.edge + range, false};
    }
  }
}

void SectorArray::add_noise(std::span<const SectorReading> truth, double sigma, Random& noise,
                            std::span<double> noisy, std::span<nav::RayReading> rays) const {
  std::size_t ray = 0;
  for (std::size_t sector = 0; sector < sectors_.size(); ++sector) {
    const double deviate = noise.normal(sigma);
    const SectorReading& reading = truth[sector];
    noisy[sector] =
        reading.seen ? std::clamp(reading.distance + deviate, 0.0, sectors_[sector].range) : reading.distance;
    const std::size_t count = rays_[sector].size();
    if (!rays.empty())
      for (std::size_t k = 0; k < count; ++k) {
        nav::RayReading& r = rays[ray + k];
        if (r.hit) r.range = std::max(0.0, r.range + deviate);
      }
    ray += count;
  }
}

// ---------------------------------------------------------------------------------------------

Scanner::Scanner(const World& world, const nav::ScannerSpec& spec)
    : world_(&world), spec_(spec), local_(world, spec.range, 0.5) {
  const int n = std::max(1, spec.rays);
  full_circle_ = spec.fov >= 2.0 * std::numbers::pi - 1e-9;
  if (full_circle_) {
    spacing_ = 2.0 * std::numbers::pi / n;
    first_ = -std::numbers::pi;
  } else if (n == 1) {
    spacing_ = spec.fov;
    first_ = 0.0;
  } else {
    spacing_ = spec.fov / (n - 1);
    first_ = -0.5 * spec.fov;
  }
  for (int i = 0; i < n; ++i) angles_.push_back(n == 1 && !full_circle_ ? 0.0 : first_ + spacing_ * i);
  for (double angle : angles_) directions_.push_back(unit_vector(angle));
}

// The rays whose body-frame angle lies in [start, start + extent] (world-relative angles turned
// by the heading), each intersected with the primitive.
void Scanner::cover(double start_angle, double extent, Vec2 origin, double heading, double ch, double sh,
                    std::uint32_t primitive, std::span<nav::RayReading> out) {
  const int n = static_cast<int>(angles_.size());
  const double body = wrap_angle(start_angle - heading);  // (-pi, pi]
  auto test = [&](int index) {
    const Vec2 body_direction = directions_[static_cast<std::size_t>(index)];
    const Vec2 direction{ch * body_direction.x - sh * body_direction.y,
                         sh * body_direction.x + ch * body_direction.y};
    nav::RayReading& r = out[static_cast<std::size_t>(index)];
    const double reach = r.hit ? r.range : spec_.range;
    const std::uint32_t one[1] = {primitive};
    const std::optional<RayHit> hit = world_->cast_ray(origin, direction, reach, one);
    if (hit) {
      r.range = hit->distance;
      r.hit = true;
    }
  };
  // Over the body frame the arc may wrap round the back: try it as is and one turn lower.
  for (double shift : {0.0, -2.0 * std::numbers::pi}) {
    const double from = (body + shift - first_) / spacing_;
    const double to = from + extent / spacing_;
    int lo = static_cast<int>(std::ceil(from - 1e-9)), hi = static_cast<int>(std::floor(to + 1e-9));
    if (full_circle_) {
      if (hi - lo + 1 >= n) {
        lo = 0;
        hi = n - 1;
      }
      for (int k = lo; k <= hi; ++k) test(((k % n) + n) % n);
      return;  // indices wrap: one pass covers the arc
    }
    lo = std::max(lo, 0);
    hi = std::min(hi, n - 1);
    for (int k = lo; k <= hi; ++k) test(k);
  }
}

void Scanner::read(const Pose2& pose, std::span<nav::RayReading> out, Random* noise) {
  const std::size_t n = angles_.size();
  for (std::size_t i = 0; i < n; ++i) out[i] = {angles_[i], spec_.range, false};
  const Vec2 origin = pose.position();
  const double ch = std::cos(pose.heading), sh = std::sin(pose.heading);
  const std::span<const std::uint32_t> candidates = local_.near(origin);
  const std::span<const Segment> segments = world_->segments();
  const std::span<const Circle> circles = world_->circles();
  for (std::uint32_t index : candidates) {
    if (index < segments.size()) {
      const Segment& s = segments[index];
      const Vec2 a = s.a - origin, b = s.b - origin;
      // Whether the segment comes within range at all.
      const Vec2 e = b - a;
      const double ee = dot(e, e);
      const double t = ee > 0.0 ? std::clamp(-dot(a, e) / ee, 0.0, 1.0) : 0.0;
      if (length(a + t * e) > spec_.range) continue;
      const double angle_a = std::atan2(a.y, a.x), angle_b = std::atan2(b.y, b.x);
      const double sweep = wrap_angle(angle_b - angle_a);  // the shorter way round (< pi off the line)
      if (sweep >= 0.0)
        cover(angle_a, sweep, origin, pose.heading, ch, sh, index, out);
      else
        cover(angle_b, -sweep, origin, pose.heading, ch, sh, index, out);
    } else {
      const Circle& c = circles[index - segments.size()];
      const Vec2 to = c.center - origin;
      const double d = length(to);
      if (d - c.radius > spec_.range) continue;
      if (d <= c.radius) {  // inside the circle: every ray meets its outline
        cover(pose.heading - std::numbers::pi, 2.0 * std::numbers::pi, origin, pose.heading, ch, sh, index,
              out);
        continue;
      }
      const double half = std::asin(std::min(1.0, c.radius / d));
      cover(std::atan2(to.y, to.x) - half, 2.0 * half, origin, pose.heading, ch, sh, index, out);
    }
  }
  if (noise != nullptr && spec_.noise_sigma > 0.0)
    for (std::size_t i = 0; i < n; ++i) {
      const double deviate = noise->normal(spec_.noise_sigma);
      if (out[i].hit) out[i].range = std::max(0.0, out[i].range + deviate);
    }
}

// ---------------------------------------------------------------------------------------------
// The paper's four sectors

namespace {
std::array<nav::SectorGeometry, kSectorCount> four_sectors(const SensorSetup& setup) {
  std::array<nav::SectorGeometry, kSectorCount> sectors;
  for (std::size_t s = 0; s < kSectorCount; ++s)
    sectors[s] = {kSectorCentres[s], setup.cone_width, setup.rays_per_sector, setup.range,
                  setup.nothing_seen};
  return sectors;
}
}  // namespace

RangeSensors::RangeSensors(const World& world, const SensorSetup& setup, const Footprint& footprint)
    : setup_(setup), sectors_(world, four_sectors(setup), footprint) {}

RangeReadings RangeSensors::add_noise(const RangeReadings& truth, Random& noise) const {
  RangeReadings readings = truth;
  std::array<double, kSectorCount> noisy{};
  sectors_.add_noise(truth.sectors, setup_.noise_sigma, noise, noisy, {});
  for (std::size_t s = 0; s < kSectorCount; ++s) readings.sectors[s].distance = noisy[s];
  return readings;
}

RangeReadings RangeSensors::read(const Pose2& pose, Random* noise) {
  if (noise != nullptr) return add_noise(read(pose, nullptr), *noise);
  RangeReadings readings;
  sectors_.read(pose, readings.sectors);
  return readings;
}

}  // namespace fuzzynav::sim
