#include <noisebench/khepera/geometry.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace noisebench::khepera {

double ray_segment_distance(Vec2 origin, Vec2 dir, Vec2 a, Vec2 b) noexcept {
  // origin + t dir = a + s (b - a); Cramer's rule on the 2x2 system.
  const Vec2 e = b - a;
  const double denom = cross(dir, e);
  // A ray parallel to the segment grazes it at most: count that as a miss,
  // which is also what a sensor would report for a wall seen edge-on.
  if (std::abs(denom) <= 1e-15 * norm(e)) return kNoHit;
  const Vec2 w = a - origin;
  const double t = cross(w, e) / denom;
  const double s = cross(w, dir) / denom;
  if (t < 0.0 || s < 0.0 || s > 1.0) return kNoHit;
  return t;
}

double ray_disc_distance(Vec2 origin, Vec2 dir, Vec2 centre, double radius) noexcept {
  // |m + t dir|^2 = r^2 with m = origin - centre: t^2 + 2 b t + c = 0.
  const Vec2 m = origin - centre;
  const double c = dot(m, m) - radius * radius;
  if (c <= 0.0) return 0.0;
  const double b = dot(m, dir);
  if (b >= 0.0) return kNoHit;  // outside and pointing away
  const double disc = b * b - c;
  if (disc < 0.0) return kNoHit;
  return -b - std::sqrt(disc);
}

Arena::Arena(double size, double corner) : size_(size), corner_(corner) {
  if (!(size > 0.0)) throw std::invalid_argument("arena_size must be > 0, got " + std::to_string(size));
  if (!(corner >= 0.0 && corner < 0.5 * size)) {
    throw std::invalid_argument("arena_corner must be in [0, arena_size / 2), got " + std::to_string(corner));
  }
  std::array<Vec2, kMaxWalls> v{};
  if (corner > 0.0) {
    v = {Vec2{corner, 0.0},         Vec2{size - corner, 0.0}, Vec2{size, corner},       Vec2{size, size - corner},
         Vec2{size - corner, size}, Vec2{corner, size},       Vec2{0.0, size - corner}, Vec2{0.0, corner}};
    count_ = 8;
  } else {
    v[0] = {0.0, 0.0};
    v[1] = {size, 0.0};
    v[2] = {size, size};
    v[3] = {0.0, size};
    count_ = 4;
  }
  for (std::size_t k = 0; k < count_; ++k) {
    const Vec2 a = v[k];
    const Vec2 b = v[(k + 1) % count_];
    const Vec2 e = b - a;
    // Counter-clockwise vertices: the inside is to the left of each edge.
    const Vec2 n = Vec2{-e.y, e.x} * (1.0 / norm(e));
    walls_[k] = Wall{a, b, n, dot(n, a)};
  }
}

double Arena::clearance(Vec2 p) const noexcept {
  double d = kNoHit;
  for (const Wall& w : walls()) d = std::min(d, w.signed_distance(p));
  return d;
}

double Arena::inner_area(double margin) const noexcept {
  const double side = size_ - 2.0 * margin;
  if (side <= 0.0) return 0.0;
  // Shrinking the octagon by `margin` moves each diagonal x + y = corner to
  // x + y = corner + margin sqrt(2); measured from the shrunk square's corner
  // the cut's legs become corner - margin (2 - sqrt(2)).
  const double leg = std::min(corner_ - margin * (2.0 - std::sqrt(2.0)), 0.5 * side);
  const double cut = leg > 0.0 ? 2.0 * leg * leg : 0.0;  // four triangles of area leg^2 / 2
  return side * side - cut;
}

}  // namespace noisebench::khepera
