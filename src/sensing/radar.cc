#include "drnsim/sensing/radar.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "drnsim/core/error.h"
#include "drnsim/grid/grid_model.h"
#include "drnsim/sensing/radar_noise.h"

namespace drnsim::sensing {
namespace {

constexpr double kDeg = M_PI / 180.0;
// Four floats in one SIMD register (GCC/Clang vector extension).
typedef float Float4 __attribute__((vector_size(16)));
constexpr double kFourPiCubed = 64.0 * M_PI * M_PI * M_PI;

void Require(bool ok, const char* key, double value, const char* expected) {
  if (!ok) ThrowInputError("", 0, std::string("radar.") + key, fmt::format("{}", value), expected);
}

}  // namespace

void ValidateRadarParams(const scene::RadarParams& p) {
  Require(p.carrier_hz > 0, "carrier_hz", p.carrier_hz, "a positive frequency in Hz");
  Require(p.array_rows >= 1, "array_rows", p.array_rows, "an integer >= 1");
  Require(p.array_cols >= 1, "array_cols", p.array_cols, "an integer >= 1");
  Require(p.element_spacing_wavelengths > 0, "element_spacing_wavelengths",
          p.element_spacing_wavelengths, "a positive spacing");
  Require(std::isfinite(p.peak_gain_dbi), "peak_gain_dbi", p.peak_gain_dbi, "a finite gain");
  Require(p.num_beams >= 1, "num_beams", p.num_beams, "an integer >= 1");
  Require(p.beam_step_deg > 0, "beam_step_deg", p.beam_step_deg, "a positive angle in degrees");
  Require(std::isfinite(p.tx_power_dbm), "tx_power_dbm", p.tx_power_dbm, "a finite power");
  Require(std::isfinite(p.noise_dbm), "noise_dbm", p.noise_dbm, "a finite power");
  Require(p.bandwidth_hz > 0, "bandwidth_hz", p.bandwidth_hz, "a positive bandwidth in Hz");
  Require(p.frame_s > 0 && NumRangeBins(p) >= 1, "frame_s", p.frame_s,
          "a duration of at least one energy bin 1/W");
  Require(p.pulses >= 1, "pulses", p.pulses, "an integer >= 1");
  Require(p.gamma > 0 && p.gamma <= 1, "gamma", p.gamma, "a threshold in (0, 1]");
  Require(std::isfinite(p.detection_margin_db), "detection_margin_db", p.detection_margin_db,
          "a finite margin in dB");
  Require(p.fan_step_deg > 0, "fan_step_deg", p.fan_step_deg, "a positive angle in degrees");
}

double PointEchoEnergyJ(const scene::RadarParams& p, double two_way_gain, double rcs_m2,
                        double range_m) {
  const double lambda = WavelengthM(p);
  const double pt_w = 1e-3 * DbToLinear(p.tx_power_dbm);
  const double r2 = range_m * range_m;
  const double pr_w = pt_w * two_way_gain * lambda * lambda * rcs_m2 / (kFourPiCubed * r2 * r2);
  return p.pulses * EnergyBinS(p) * pr_w;
}

std::vector<double> ReflectivityByMaterial(const scene::SceneSpec& spec,
                                           const scene::TriangleSoup& soup) {
  std::vector<double> rho;
  rho.reserve(soup.material_names.size());
  for (const auto& name : soup.material_names) rho.push_back(spec.Material(name).reflectivity);
  if (rho.empty()) rho.push_back(spec.Material("default").reflectivity);
  return rho;
}

RadarModel::RadarModel(std::shared_ptr<const RadarFan> fan, const geometry::RayScene& scene,
                       std::vector<double> reflectivity_by_material,
                       std::vector<scene::PointScatterer> scatterers)
    : fan_(std::move(fan)),
      scene_(&scene),
      reflectivity_(std::move(reflectivity_by_material)),
      scatterers_(std::move(scatterers)) {
  DRNSIM_DEMAND(fan_ != nullptr);
  ValidateRadarParams(params());
  for (double r : reflectivity_)
    Require(r >= 0 && r <= 1, "material reflectivity", r, "a reflectivity in [0, 1]");
  for (const auto& s : scatterers_)
    Require(s.rcs_m2 > 0, "scatterer rcs_m2", s.rcs_m2, "a positive RCS in m^2");
  num_bins_ = NumRangeBins(params());
  const double lambda = WavelengthM(params());
  echo_constant_ = params().pulses * EnergyBinS(params()) * 1e-3 *
                   DbToLinear(params().tx_power_dbm) * lambda * lambda / kFourPiCubed;
}

RadarModel RadarModel::ForGrid(const grid::GridModel& model, std::shared_ptr<const RadarFan> fan) {
  if (!fan) fan = std::make_shared<const RadarFan>(model.spec().radar);
  return RadarModel(std::move(fan), model.rays(),
                    ReflectivityByMaterial(model.spec(), model.soup()), model.spec().scatterers);
}

void RadarModel::Scan(const Eigen::Vector3d& position_m, double heading_deg, RadarScratch& s,
                      std::span<double> energy_j) const {
  DRNSIM_DEMAND(energy_j.size() == matrix_size());
  const RadarFan& fan = *fan_;
  const scene::RadarParams& p = fan.params();
  const int n_rays = fan.num_rays();
  const int n_beams = p.num_beams;
  const int n_bins = num_bins_;
  const int stride = fan.gain_stride();
  const size_t nr = static_cast<size_t>(n_rays);
  if (s.rays.size() != nr) s.rays.resize(nr);
  if (s.hits.size() != nr) s.hits.resize(nr);
  const size_t acc_size = static_cast<size_t>(n_bins) * stride;
  if (s.accumulator.size() != acc_size) s.accumulator.resize(acc_size);

  // Fan in world coordinates: body x = heading, y = left, z = up (radar_array.h).
  const double h = heading_deg * kDeg;
  const float ch = static_cast<float>(std::cos(h)), sh = static_cast<float>(std::sin(h));
  const Eigen::Vector3f origin = position_m.cast<float>();
  const float t_far = static_cast<float>(MaxRangeM(p));
  const Eigen::Vector3f* dirs = fan.directions().data();
  for (size_t k = 0; k < nr; ++k) {
    geometry::Ray& r = s.rays[k];
    const Eigen::Vector3f& d = dirs[k];
    r.origin = origin;
    r.direction = Eigen::Vector3f(ch * d.x() - sh * d.y(), sh * d.x() + ch * d.y(), d.z());
    r.t_near_m = 0.0f;
    r.t_far_m = t_far;
  }
  scene_->ClosestHits(s.rays, s.hits, geometry::RayScene::Coherence::kCoherent);  // 4×4 tiles

  // Deposit: a bin-major accumulator, so that the (padded) beams of a ray are contiguous and
  // the inner loop is a 4-wide SIMD multiply–add. Accumulated in float, in units of
  // 4 N_p T_ED P_t λ²/(4π)³ (the per-ray terms ρ cosθ / R² · G_tx G_rx dΩ span ≈ 1e-12…1e4),
  // and scaled to joules in double at the end.
  float* acc = s.accumulator.data();
  std::fill(acc, acc + acc_size, 0.0f);
  const double* rho = reflectivity_.data();
  const size_t n_materials = reflectivity_.size();
  const RangeBinner range_bin(p);
  for (size_t k = 0; k < nr; ++k) {
    const geometry::Hit& hit = s.hits[k];
    if (!hit.hit()) continue;
    const double range = hit.distance_m;
    const int bin = range_bin(range);
    if (bin < 0) continue;
    DRNSIM_DEMAND(hit.material < n_materials);
    const double cos_inc = std::max(0.0f, -hit.normal.dot(s.rays[k].direction));
    // ρ cosθ / R² of the ray's RCS 4ρ cosθ R² dΩ over the radar equation's R⁴ (spec §4).
    const float w = static_cast<float>(rho[hit.material] * cos_inc / (range * range));
    if (w == 0.0f) continue;
    const float* g = fan.gains(static_cast<int>(k));
    float* a = acc + static_cast<size_t>(bin) * stride;
    // Blocks of 4 floats (gain_stride is a multiple of 4) as a GCC/Clang vector type: one SSE
    // (or NEON) multiply–add per block; the compiler does not vectorise this loop at -O2.
    const Float4 wv = {w, w, w, w};
    for (int b = 0; b < stride; b += 4) {
      Float4 av, gv;
      std::memcpy(&av, a + b, sizeof av);
      std::memcpy(&gv, g + b, sizeof gv);
      av += wv * gv;
      std::memcpy(a + b, &av, sizeof av);
    }
  }
  const double unit_j = 4.0 * echo_constant_;
  for (int b = 0; b < n_beams; ++b)
    for (int bin = 0; bin < n_bins; ++bin)
      energy_j[static_cast<size_t>(b) * n_bins + bin] =
          unit_j * static_cast<double>(acc[static_cast<size_t>(bin) * stride + b]);

  // Point scatterers: exact direction, occlusion ray on the segment (spec §4).
  if (scatterers_.empty()) return;
  const double cd = std::cos(h), sd = std::sin(h);
  for (const auto& sc : scatterers_) {
    const Eigen::Vector3d v = sc.position_m - position_m;
    const double range = v.norm();
    const int bin = RangeBin(p, range);
    if (bin < 0 || range <= 0) continue;
    const Eigen::Vector3d u_world = v / range;
    const Eigen::Vector3d u(cd * u_world.x() + sd * u_world.y(),
                            -sd * u_world.x() + cd * u_world.y(), u_world.z());
    if (!InFieldOfView(fan.fan_params(), u)) continue;
    geometry::Ray ray;
    ray.origin = origin;
    ray.direction = u_world.cast<float>();
    // Stop a hair short so that a scatterer on a surface is not hidden by that surface.
    ray.t_far_m = static_cast<float>(range - std::max(1e-4, 1e-5 * range));
    if (scene_->Occluded(ray)) continue;
    for (int b = 0; b < n_beams; ++b) {
      const double g2 = TwoWayGain(p, u, BeamAzimuthDeg(p, b) * kDeg);
      energy_j[static_cast<size_t>(b) * n_bins + bin] += PointEchoEnergyJ(p, g2, sc.rcs_m2, range);
    }
  }
}

void RadarModel::Scan(const Eigen::Vector3d& position_m, double heading_deg, RadarScratch& scratch,
                      RangeAngleMatrix& out) const {
  if (out.num_beams != num_beams() || out.num_bins != num_bins_ ||
      out.energy_j.size() != matrix_size())
    out.Resize(num_beams(), num_bins_);
  Scan(position_m, heading_deg, scratch, std::span<double>(out.energy_j));
}

RangeAngleMatrix RadarModel::Scan(const Eigen::Vector3d& position_m, double heading_deg) const {
  RadarScratch scratch;
  RangeAngleMatrix m;
  Scan(position_m, heading_deg, scratch, m);
  return m;
}

void ComputeScanVector(const scene::RadarParams& p, std::span<const double> energy_j,
                       ScanVector& out) {
  const int n_beams = p.num_beams;
  const int n_bins = NumRangeBins(p);
  DRNSIM_DEMAND(energy_j.size() == static_cast<size_t>(n_beams) * n_bins);
  out.range_m.resize(static_cast<size_t>(n_beams));
  const double gate = DetectionThresholdJ(p);
  for (int b = 0; b < n_beams; ++b) {
    const double* e = energy_j.data() + static_cast<size_t>(b) * n_bins;
    const double peak = *std::max_element(e, e + n_bins);
    double range = ScanVector::kNoReturn;
    if (peak > gate) {
      const double level = p.gamma * peak;
      for (int s = 0; s < n_bins; ++s)
        if (e[s] > level) {
          range = BinCentreRangeM(p, s);
          break;
        }
      // γ ≤ 1 and peak > 0: the peak bin itself is above γ·peak unless γ = 1.
      if (range < 0)
        range = BinCentreRangeM(p, static_cast<int>(std::max_element(e, e + n_bins) - e));
    }
    out.range_m[static_cast<size_t>(b)] = range;
  }
}

ScanVector ComputeScanVector(const scene::RadarParams& p, const RangeAngleMatrix& m) {
  ScanVector v;
  ComputeScanVector(p, m.energy_j, v);
  return v;
}

}  // namespace drnsim::sensing
