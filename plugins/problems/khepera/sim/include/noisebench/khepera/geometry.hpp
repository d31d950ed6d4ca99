/// @file geometry.hpp
/// Plane geometry of the Khepera simulator: vectors, ray casts and the arena.
///
/// The simulator (simulator.hpp) casts one ray per proximity sensor against
/// the arena's walls and the other robots' discs, and keeps every robot disc
/// inside the arena. Both need only what is here: a 2-D vector, the distance
/// along a ray to a segment or a disc, and the arena as a convex polygon whose
/// walls are kept as half-planes (inward unit normal and offset), so that
/// "how far is this point from the wall" is one dot product.
///
/// The arena is the 1 m square with its four corners cut by right-isosceles
/// blocks of docs/khepera.md ("Arena"): a convex octagon. Convexity is what the
/// simulator relies on: a ray leaving a point inside meets exactly one wall,
/// and a disc is inside exactly when its centre is at least its radius from
/// every wall's line.
///
/// Example:
///   Arena arena(1.0, 0.1);
///   double d = ray_segment_distance({0.5, 0.5}, {0, -1}, {0, 0}, {1, 0});  // 0.5
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>

namespace noisebench::khepera {

/// A point or direction in the arena frame (metres; x right, y up).
struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2 operator+(Vec2 o) const noexcept { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(Vec2 o) const noexcept { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator*(double s) const noexcept { return {x * s, y * s}; }
  constexpr Vec2& operator+=(Vec2 o) noexcept {
    x += o.x;
    y += o.y;
    return *this;
  }
  constexpr Vec2& operator-=(Vec2 o) noexcept {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  constexpr bool operator==(const Vec2&) const noexcept = default;
};

/// Dot product.
constexpr double dot(Vec2 a, Vec2 b) noexcept { return a.x * b.x + a.y * b.y; }
/// z component of the cross product (positive when b is counter-clockwise of a).
constexpr double cross(Vec2 a, Vec2 b) noexcept { return a.x * b.y - a.y * b.x; }
/// Euclidean length.
inline double norm(Vec2 a) noexcept { return std::sqrt(dot(a, a)); }
/// `v` rotated by the angle whose cosine and sine are the components of the
/// unit vector `r` (complex multiplication): rotating by a heading vector maps
/// the robot frame to the arena frame.
constexpr Vec2 rotate(Vec2 v, Vec2 r) noexcept { return {r.x * v.x - r.y * v.y, r.y * v.x + r.x * v.y}; }

/// "No hit": the value every ray cast returns when the ray misses.
inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

/// Distance along the ray `origin + t * dir` (t >= 0, `dir` a unit vector) to
/// the segment [a, b]; kNoHit when the ray misses it or runs parallel to it.
/// Example: ray_segment_distance({0.5, 0.5}, {0, -1}, {0, 0}, {1, 0}) == 0.5.
double ray_segment_distance(Vec2 origin, Vec2 dir, Vec2 a, Vec2 b) noexcept;

/// Distance along the ray `origin + t * dir` (t >= 0, `dir` a unit vector) to
/// the disc of centre `centre` and radius `radius`: 0 when the origin is inside
/// the disc, kNoHit when the ray misses it.
/// Example: ray_disc_distance({0, 0}, {1, 0}, {0.1, 0}, 0.03) == 0.07.
double ray_disc_distance(Vec2 origin, Vec2 dir, Vec2 centre, double radius) noexcept;

/// One wall of the arena: the segment [a, b] and its line as a half-plane,
/// the free side being `dot(normal, p) >= offset` (`normal` unit, pointing
/// into the arena).
struct Wall {
  Vec2 a, b;
  Vec2 normal;
  double offset = 0.0;

  /// Signed distance of `p` from the wall's line, positive on the free side.
  constexpr double signed_distance(Vec2 p) const noexcept { return dot(normal, p) - offset; }
};

/// The arena: a `size` x `size` square with corner origin (0, 0), each corner
/// cut by a right-isosceles block of legs `corner` (0: a plain square). Walls
/// are listed counter-clockwise starting with the bottom one.
class Arena {
 public:
  /// Most walls an arena has (the octagon).
  static constexpr std::size_t kMaxWalls = 8;

  /// Builds the arena. Throws std::invalid_argument unless size > 0 and
  /// 0 <= corner < size / 2.
  Arena(double size, double corner);

  /// The walls (8, or 4 when `corner` is 0), counter-clockwise.
  std::span<const Wall> walls() const noexcept { return {walls_.data(), count_}; }
  double size() const noexcept { return size_; }
  double corner() const noexcept { return corner_; }

  /// Smallest signed distance of `p` from any wall's line: at least `r` when
  /// a disc of radius r centred at p lies inside the arena.
  double clearance(Vec2 p) const noexcept;

  /// Area of the region where a disc centre may lie so that the disc keeps
  /// `margin` from every wall (the arena shrunk by `margin`); 0 when empty.
  double inner_area(double margin) const noexcept;

 private:
  std::array<Wall, kMaxWalls> walls_{};
  std::size_t count_ = 0;
  double size_ = 0.0;
  double corner_ = 0.0;
};

}  // namespace noisebench::khepera
