// claydem::core::Walls -- rigid boundaries: straight segments and infinite lines.
//
// A segment wall is two-sided (the contact normal runs from the closest point of the
// segment to the disc centre; its end points act as rounded corners). A line wall is a
// half-plane boundary: particles live on the side its unit normal points to.
// A wall moves with a prescribed velocity, or is servo-controlled along its normal
// (line: the given normal; segment: the left normal of p0 -> p1) to hold a target force.
// Every step it collects the force and moment (about its reference point: the segment
// midpoint or the line's point) that the particles exert on it.
// Units: m, m/s, N per metre of thickness, N.m/m.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "claydem/core/vec2.h"

namespace claydem::core {

enum class WallKind : uint8_t { kSegment, kLine };
enum class WallControl : uint8_t { kVelocity, kServo };

struct Wall {
  std::string name;
  WallKind kind = WallKind::kSegment;
  Vec2 p0, p1;  // segment end points (segment) | p0 = point on the line (line)
  Vec2 normal;  // unit normal (line); left normal of p0->p1 (segment, derived)
  int32_t material = 0;
  WallControl control = WallControl::kVelocity;
  Vec2 velocity;  // m/s, prescribed (velocity control) or current (servo)
  // velocity control with a ramp: the velocity grows linearly from ramp_from to
  // ramp_to between times ramp_t0 and ramp_t0 + ramp_duration (s)
  Vec2 ramp_from, ramp_to;
  double ramp_t0 = 0.0, ramp_duration = 0.0;
  // servo: drive the wall along `normal` so that the normal force the particles exert
  // on it (positive when they push against it) approaches servo_target_N.
  double servo_target_N = 0.0;
  double servo_max_speed = 0.0;    // m/s cap
  double servo_gain_factor = 0.5;  // fraction of the stable gain, in (0, 1]
  // measurements of the last step
  Vec2 force;  // N/m exerted by the particles on the wall
  double moment = 0.0;
  double stiffness_sum = 0.0;  // sum of normal contact stiffnesses (servo gain)
  int32_t contacts = 0;
  Vec2 displacement;  // total displacement since the start, m
  double work = 0.0;  // work done by the wall on the particles, J/m

  Vec2 reference() const { return kind == WallKind::kSegment ? 0.5 * (p0 + p1) : p0; }
};

// A line wall through `point`; particles on the side of `normal` (normalised here).
inline Wall line_wall(std::string name, Vec2 point, Vec2 normal, int32_t material) {
  Wall w;
  w.name = std::move(name);
  w.kind = WallKind::kLine;
  w.p0 = w.p1 = point;
  w.normal = (1.0 / norm(normal)) * normal;
  w.material = material;
  return w;
}

// A segment wall from p0 to p1 (p0 != p1); its normal is the left normal of p0 -> p1.
inline Wall segment_wall(std::string name, Vec2 p0, Vec2 p1, int32_t material) {
  Wall w;
  w.name = std::move(name);
  w.kind = WallKind::kSegment;
  w.p0 = p0;
  w.p1 = p1;
  const Vec2 e = (1.0 / norm(p1 - p0)) * (p1 - p0);
  w.normal = {-e.y, e.x};
  w.material = material;
  return w;
}

}  // namespace claydem::core
