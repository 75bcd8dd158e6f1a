#include "drnsim/scene/flight_params.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "drnsim/core/error.h"

namespace drnsim::scene {
namespace {

[[noreturn]] void Fail(const std::string& field, double got, const std::string& expected) {
  ThrowInputError("", 0, "flight." + field, fmt::format("{}", got), expected);
}
void RequirePositive(const std::string& field, double v, const std::string& unit) {
  if (!(std::isfinite(v) && v > 0)) Fail(field, v, "a finite value > 0 " + unit);
}
void RequireNonNegative(const std::string& field, double v, const std::string& unit) {
  if (!(std::isfinite(v) && v >= 0)) Fail(field, v, "a finite value >= 0 " + unit);
}

// Above this many physics steps one StepUntilArrived call is surely a configuration mistake.
constexpr double kMaxStepsPerCall = 1e9;

}  // namespace

void FlightParams::Validate() const {
  RequirePositive("mass_kg", mass_kg, "kg");
  RequirePositive("radius_m", radius_m, "m");
  RequireNonNegative("linear_drag_ns_per_m", linear_drag_ns_per_m, "N·s/m");
  RequirePositive("max_accel_mps2", max_accel_mps2, "m/s²");
  RequirePositive("max_speed_mps", max_speed_mps, "m/s");
  RequirePositive("braking_accel_mps2", braking_accel_mps2, "m/s²");
  if (!(braking_accel_mps2 <= max_accel_mps2))
    Fail("braking_accel_mps2", braking_accel_mps2,
         fmt::format("<= max_accel_mps2 = {} m/s²", max_accel_mps2));
  RequirePositive("position_gain_per_s", position_gain_per_s, "1/s");
  RequirePositive("velocity_gain_per_s", velocity_gain_per_s, "1/s");
  RequirePositive("physics_rate_hz", physics_rate_hz, "Hz");
  // Explicit first-order velocity loop: k_v·dt ≤ 0.5 keeps it monotone with margin.
  if (!(velocity_gain_per_s <= 0.5 * physics_rate_hz))
    Fail("velocity_gain_per_s", velocity_gain_per_s,
         fmt::format("<= physics_rate_hz / 2 = {} 1/s", 0.5 * physics_rate_hz));
  // Contacts are seen kContactLookahead_m ahead; two UAVs closing at v_max each must not cover
  // more than that in one step, or they may overlap before the solver sees them.
  if (!(2 * max_speed_mps / physics_rate_hz <= kFlightContactLookahead_m))
    Fail("physics_rate_hz", physics_rate_hz,
         fmt::format(">= 2 · max_speed_mps / {} m = {} Hz (Bullet's contact look-ahead)",
                     kFlightContactLookahead_m, 2 * max_speed_mps / kFlightContactLookahead_m));
  RequirePositive("arrival_tolerance_m", arrival_tolerance_m, "m");
  RequirePositive("arrival_speed_mps", arrival_speed_mps, "m/s");
  RequirePositive("step_timeout_s", step_timeout_s, "s");
  if (!(step_timeout_s * physics_rate_hz <= kMaxStepsPerCall))
    Fail("step_timeout_s", step_timeout_s,
         fmt::format("<= {} s (1e9 steps at physics_rate_hz)", kMaxStepsPerCall / physics_rate_hz));
  RequirePositive("max_yaw_rate_dps", max_yaw_rate_dps, "degrees/s");
  RequireNonNegative("yaw_hold_distance_m", yaw_hold_distance_m, "m");
  RequireNonNegative("gravity_mps2", gravity_mps2, "m/s²");
  RequireNonNegative("friction", friction, "");
  if (!(std::isfinite(restitution) && restitution >= 0 && restitution <= 1))
    Fail("restitution", restitution, "a value in [0, 1]");
}

}  // namespace drnsim::scene
