#include "drnsim/scene/scene_spec.h"

#include <fmt/format.h>

#include "drnsim/core/error.h"

namespace drnsim::scene {
namespace {

params::Field Level(std::string key, double& v, const char* unit) {
  return params::Double(std::move(key), v).In(-kMaxLevel_db, kMaxLevel_db).Unit(unit);
}
params::Field Frequency(std::string key, double& v) {
  return params::Double(std::move(key), v).AboveTo(0, kMaxFrequency_hz).Unit("Hz");
}
params::Field Length(std::string key, double& v) {
  return params::Double(std::move(key), v).AboveTo(0, kMaxCoordinate_m).Unit("m");
}

// A positive length within the coordinate range, with the reader's message ("a positive cell
// size in metres (at most 1e+06 m)").
params::Field PositiveLength(std::string key, double& v, const char* what) {
  return Length(std::move(key), v).Expect(fmt::format("{} (at most {} m)", what, kMaxCoordinate_m));
}

}  // namespace

// docs/model.md §1.
std::vector<params::Field> Fields(GridSpec& g) {
  return {
      PositiveLength("cell_m", g.cell_m, "a positive cell size in metres").Doc("Δ, cell side"),
      PositiveLength("altitude_m", g.altitude_m, "a positive altitude in metres")
          .Doc("h, flight altitude"),
      params::Double("bounds_snap_m", g.bounds_snap_m)
          .In(0, 1)
          .Unit("m")
          .Doc("automatic bounds rounded to multiples of this (0: not rounded), so that float "
               "noise in the geometry cannot move cell boundaries (docs/grid.md)"),
      params::Enum("unreachable_targets", g.unreachable_targets, kUnreachableTargetsNames)
          .Doc("a target that no flying UAV's start can reach: `error` (exit 2) or `allow` "
               "(docs/grid.md, \"Reachability\")"),
  };
}

std::vector<params::Field> UavFields(SceneSpec& s) {
  return {
      PositiveLength("radius_m", s.uav_radius_m, "a positive radius in metres")
          .Doc("radius of the UAV's collision sphere (grid occupancy, flight mode's bodies)"),
  };
}

// docs/model.md §3 (eqs. 1–3).
std::vector<params::Field> Fields(RadioParams& r) {
  using params::Double;
  return {
      Frequency("carrier_hz", r.carrier_hz).Doc("carrier"),
      Frequency("bandwidth_hz", r.bandwidth_hz).Doc("bandwidth"),
      Level("uav_gain_dbi", r.uav_gain_dbi, "dBi").Doc("G_i"),
      Level("target_gain_dbi", r.target_gain_dbi, "dBi").Doc("G_n **[choice]**"),
      Double("pathloss_exponent", r.pathloss_exponent).AboveTo(0, 10).Doc("α_pl"),
      Length("reference_distance_m", r.reference_distance_m)
          .Doc("d_1 (distances below d_1/2 are clamped to d_1/2)"),
      Double("shadowing_los_db", r.shadowing_los_db)
          .In(0, 100)
          .Unit("dB")
          .Doc("σ_s in line of sight"),
      Double("shadowing_nlos_db", r.shadowing_nlos_db)
          .In(0, 100)
          .Unit("dB")
          .Doc("σ_s out of line of sight"),
      Double("nlos_loss_db", r.nlos_loss_db).In(0, 1000).Unit("dB").Doc("L_NLOS"),
      Level("noise_dbm", r.noise_dbm, "dBm").Doc("receiver noise"),
      Level("decode_snr_db", r.decode_snr_db, "dB").Doc("decode threshold"),
      Length("success_distance_m", r.success_distance_m)
          .Doc("ζ = the noiseless LOS SNR at this distance"),
      params::Bool("per_wall_attenuation", r.per_wall_attenuation)
          .Doc("walls crossed × material `wall_loss_db` instead of L_NLOS"),
  };
}

// docs/model.md §4, App. A. Checks across keys (the steering span, the range bins) are the
// scene reader's, after these.
std::vector<params::Field> Fields(RadarParams& r) {
  using params::Double, params::Int;
  return {
      Frequency("carrier_hz", r.carrier_hz).Doc("carrier"),
      Int("array_rows", r.array_rows).In(1, kMaxArrayElementsPerSide).Doc("planar array: rows"),
      Int("array_cols", r.array_cols).In(1, kMaxArrayElementsPerSide).Doc("and columns"),
      Double("element_spacing_wavelengths", r.element_spacing_wavelengths)
          .AboveTo(0, 100)
          .Doc("element spacing in wavelengths"),
      Level("peak_gain_dbi", r.peak_gain_dbi, "dBi").Doc("peak array gain"),
      Int("num_beams", r.num_beams)
          .In(1, kMaxBeams)
          .Doc("beams, steered symmetrically about the heading (−60° … +60° by default); "
               "(num_beams − 1) · beam_step_deg / 2 ≤ 90°"),
      Double("beam_step_deg", r.beam_step_deg)
          .AboveTo(0, 180)
          .Unit("degrees")
          .Doc("steering step between beams"),
      Level("tx_power_dbm", r.tx_power_dbm, "dBm").Doc("transmit power"),
      Level("noise_dbm", r.noise_dbm, "dBm").Doc("receiver noise"),
      Frequency("bandwidth_hz", r.bandwidth_hz).Doc("W; energy bin T_ED = 1/W"),
      Double("frame_s", r.frame_s)
          .Above(0)
          .Unit("s")
          .Doc("T_f (max range c·T_f/2 = 7.5 m; 25e-9 for 3.75 m), with frame_s · bandwidth_hz "
               "between 1 and 4096 range bins. Missions override it with the mission config's "
               "`radar.range_m` (T_f = 2·RR/c, default 7.5 m); `drnsim radar scan` uses it as "
               "given"),
      Int("pulses", r.pulses).In(1, kMaxPulses).Doc("N_p **[choice]**"),
      Double("gamma", r.gamma).AboveTo(0, 1).Doc("scan-vector threshold γ **[choice]**"),
      Level("detection_margin_db", r.detection_margin_db, "dB")
          .Doc("a beam detects only if its peak bin exceeds the mean noise by this **[choice]**"),
      Double("fan_step_deg", r.fan_step_deg)
          .In(kMinFanStep_deg, 90)
          .Unit("degrees")
          .Doc("ray-fan resolution"),
  };
}

const MaterialSpec& SceneSpec::Material(const std::string& material_name) const {
  const MaterialSpec* fallback = nullptr;
  for (const auto& m : materials) {
    if (m.name == material_name) return m;
    if (m.name == "default") fallback = &m;
  }
  DRNSIM_DEMAND(fallback != nullptr);
  return *fallback;
}

}  // namespace drnsim::scene
