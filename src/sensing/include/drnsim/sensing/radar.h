// The radar's echo model (docs/model.md §4, App. A eqs. 29–30): the noiseless range–angle matrix of
// a pose, traced through the scene's Embree BVH with the ray fan of radar_array.h, plus the scene's
// point scatterers. Noise is added separately (radar_noise.h), so that the noiseless matrix can be
// cached per (cell, heading) (radar_cache.h).
//
// Units. Every matrix entry is an energy in joules, summed over the N_p pulses (eq. 29): an
// echo of received power P_r lands in one bin with energy N_p · P_r · T_ED.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <span>
#include <vector>

#include "drnsim/geometry/ray_scene.h"
#include "drnsim/scene/scene_spec.h"
#include "drnsim/sensing/radar_array.h"
#include "drnsim/sensing/radar_types.h"

namespace drnsim::grid {
class GridModel;
}

namespace drnsim::sensing {

/// Throws InputError naming the key ("radar.<key>") when a parameter is out of range
/// (what the scene parser checks, for parameters built in code).
void ValidateRadarParams(const scene::RadarParams& p);

/// T_ED = 1/W (s).
inline double EnergyBinS(const scene::RadarParams& p) { return 1.0 / p.bandwidth_hz; }
/// Maps a one-way range to its energy bin (docs/model.md §4): floor(2R / (c·T_ED)), or −1 when the
/// round trip 2R/c ≥ T_f (the echo arrives after the frame and is dropped) or R < 0.
struct RangeBinner {
  explicit RangeBinner(const scene::RadarParams& p)
      : frame_s(p.frame_s), bandwidth_hz(p.bandwidth_hz), num_bins(NumRangeBins(p)) {}
  int operator()(double range_m) const {
    if (!(range_m >= 0)) return -1;
    const double delay_s = range_m * (2.0 / kSpeedOfLight_mps);  // round trip 2R/c
    if (delay_s >= frame_s) return -1;
    const int bin = static_cast<int>(delay_s * bandwidth_hz);  // ≥ 0: truncation = floor
    return bin < num_bins ? bin : -1;
  }
  double frame_s;
  double bandwidth_hz;
  int num_bins;
};
inline int RangeBin(const scene::RadarParams& p, double range_m) { return RangeBinner(p)(range_m); }
/// Centre of bin s as a one-way range, (s + ½)·c·T_ED/2 (m): the scan vector's range.
inline double BinCentreRangeM(const scene::RadarParams& p, int bin) {
  return (bin + 0.5) * BinRangeM(p);
}

/// Radar equation (docs/model.md §4) as the energy of one bin over N_p pulses (J):
///   E = N_p · T_ED · P_t G_tx G_rx λ² σ / ((4π)³ R⁴).
double PointEchoEnergyJ(const scene::RadarParams& p, double two_way_gain, double rcs_m2,
                        double range_m);
/// RCS carried by a ray of solid angle dΩ that hits a diffuse (Lambertian, BRDF ρ/π) surface
/// at range R and incidence θ (docs/model.md §4): σ = σ⁰(θ) R² dΩ / cos θ with σ⁰ = 4ρ cos²θ, i.e.
/// 4ρ cos θ R² dΩ (m²).
inline double DiffuseRayRcsM2(double reflectivity, double cos_incidence, double range_m,
                              double solid_angle_sr) {
  return 4.0 * reflectivity * cos_incidence * range_m * range_m * solid_angle_sr;
}

/// Per-thread working memory of a traced scan, sized on first use and reused: a scan
/// allocates nothing once its scratch has been used for the same fan.
struct RadarScratch {
  /// The one packet the fan is traced through, 16 rays at a time (one element once used; a
  /// vector, not a member, so that the 64-byte alignment is the allocator's business).
  std::vector<geometry::RayPacket16> packet;
  /// bins × gain_stride, bin-major, in units of 4·N_p T_ED P_t λ²/(4π)³ (see Scan).
  std::vector<float> accumulator;
};

/// ρ per MaterialId of `soup`, from the spec's materials (unknown names: "default").
std::vector<double> ReflectivityByMaterial(const scene::SceneSpec& spec,
                                           const scene::TriangleSoup& soup);

/// Immutable echo model of one scene: the fan (shared), the ray scene, ρ per material and the
/// point scatterers. Scan is const and thread-safe (each thread brings its own scratch).
class RadarModel {
 public:
  /// `scene` must outlive the model. `reflectivity_by_material[m]` is ρ of MaterialId m and
  /// must cover every material of the scene's soup.
  RadarModel(std::shared_ptr<const RadarFan> fan, const geometry::RayScene& scene,
             std::vector<double> reflectivity_by_material,
             std::vector<scene::PointScatterer> scatterers = {});
  /// The model of a loaded scene: its radar parameters, materials and scatterers. `fan` null =
  /// a new fan of the scene's RadarParams and default RadarFanParams. `model` must outlive it.
  static RadarModel ForGrid(const grid::GridModel& model,
                            std::shared_ptr<const RadarFan> fan = nullptr);

  const scene::RadarParams& params() const { return fan_->params(); }
  const RadarFan& fan() const { return *fan_; }
  const std::shared_ptr<const RadarFan>& shared_fan() const { return fan_; }
  int num_beams() const { return params().num_beams; }
  int num_bins() const { return num_bins_; }
  /// num_beams × num_bins, the length of a matrix's energy_j.
  size_t matrix_size() const { return static_cast<size_t>(num_beams()) * num_bins_; }
  /// ρ per MaterialId and the point scatterers: with the fan and the scene's triangles,
  /// everything a scan depends on (the radar cache file's key, radar_cache_file.h).
  const std::vector<double>& reflectivity_by_material() const { return reflectivity_; }
  const std::vector<scene::PointScatterer>& scatterers() const { return scatterers_; }

  /// The noiseless range–angle matrix (J, over N_p pulses; row-major by beam, as
  /// RangeAngleMatrix) seen from `position_m` looking along `heading_deg` (counter-clockwise
  /// from +x, docs/model.md §1). `energy_j` must hold matrix_size() values; it is overwritten.
  ///
  /// Fan rays (origin = position, t ∈ (0, c·T_f/2]) are traced with RayScene::ClosestHits; a
  /// hit at range R, incidence θ on a material of reflectivity ρ adds, to every beam b, the
  /// energy PointEchoEnergyJ of the ray's RCS 4ρ cosθ R² dΩ with the beam's two-way gain,
  ///   N_p T_ED P_t λ² / (4π)³ · [G_tx G_rx dΩ]_(ray, b) · 4ρ cos θ / R²,
  /// to bin RangeBin(R). Each point scatterer inside the field of view and not occluded
  /// (RayScene::Occluded on the segment) adds PointEchoEnergyJ at its exact direction.
  void Scan(const Eigen::Vector3d& position_m, double heading_deg, RadarScratch& scratch,
            std::span<double> energy_j) const;
  /// The fan's rays in world coordinates at this pose, exactly as Scan traces them (ray k of
  /// the fan in out[k]; out.size() must be fan().num_rays()). For benchmarks and tests: Scan
  /// itself builds them packet by packet and never materialises the array.
  void FanRays(const Eigen::Vector3d& position_m, double heading_deg,
               std::span<geometry::Ray> out) const;
  /// Scan into `out` (resized if needed).
  void Scan(const Eigen::Vector3d& position_m, double heading_deg, RadarScratch& scratch,
            RangeAngleMatrix& out) const;
  /// Convenience: allocates its own scratch and matrix.
  RangeAngleMatrix Scan(const Eigen::Vector3d& position_m, double heading_deg) const;

 private:
  std::shared_ptr<const RadarFan> fan_;
  const geometry::RayScene* scene_;
  std::vector<double> reflectivity_;
  std::vector<scene::PointScatterer> scatterers_;
  int num_bins_ = 0;
  double echo_constant_ = 0;  ///< N_p T_ED P_t λ² / (4π)³ (J·m²)
  /// Body-frame fan directions packet by packet, x[16] y[16] z[16] per packet of 16
  /// consecutive rays (the last packet zero padded): one contiguous 192-byte read per packet.
  std::vector<float> packet_dirs_;
};

/// The scan vector (docs/model.md §4, App. A): for each beam b with peak bin energy
/// max_s e_bs > DetectionThresholdJ (the detection gate), the range BinCentreRangeM of the
/// first bin s with e_bs > γ·max_s e_bs; otherwise ScanVector::kNoReturn. `energy_j` is a
/// matrix of num_beams × NumRangeBins values (noisy, or noiseless to see the mean picture).
/// `out.range_m` is resized to num_beams (no allocation once sized).
void ComputeScanVector(const scene::RadarParams& p, std::span<const double> energy_j,
                       ScanVector& out);
ScanVector ComputeScanVector(const scene::RadarParams& p, const RangeAngleMatrix& m);

}  // namespace drnsim::sensing
