// The packet-by-packet traced scan (RadarModel::Scan) against the unfused tracer it replaced:
// the whole fan as a Ray array (RadarModel::FanRays), RayScene::ClosestHits over it, then a
// ray-by-ray deposit into the bin-major float accumulator. Both must give the same matrix bit
// for bit (every noiseless result of the project, the grid-mode radar cache included, comes
// from Scan), over many random poses and headings in real scenes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "drnsim/grid/grid_model.h"
#include "drnsim/sensing/radar.h"
#include "radar_test_support.h"

namespace drnsim::sensing {
namespace {

typedef float Float4 __attribute__((vector_size(16)));

// The traced part of the scan as it was before the packet tracer (6165ffc), kept verbatim in
// its arithmetic: same rays, same Embree call, same float accumulation in ray order.
std::vector<double> UnfusedScan(const RadarModel& radar, const geometry::RayScene& scene,
                                const std::vector<double>& rho, const Eigen::Vector3d& position_m,
                                double heading_deg) {
  const RadarFan& fan = radar.fan();
  const scene::RadarParams& p = fan.params();
  const size_t nr = static_cast<size_t>(fan.num_rays());
  const int n_bins = radar.num_bins(), stride = fan.gain_stride();
  std::vector<geometry::Ray> rays(nr);
  std::vector<geometry::Hit> hits(nr);
  radar.FanRays(position_m, heading_deg, rays);
  scene.ClosestHits(rays, hits, geometry::RayScene::Coherence::kCoherent);
  std::vector<float> acc(static_cast<size_t>(n_bins) * stride, 0.0f);
  const RangeBinner range_bin(p);
  for (size_t k = 0; k < nr; ++k) {
    const geometry::Hit& hit = hits[k];
    if (!hit.hit()) continue;
    const double range = hit.distance_m;
    const int bin = range_bin(range);
    if (bin < 0) continue;
    const double cos_inc = std::max(0.0f, -hit.normal.dot(rays[k].direction));
    const float w = static_cast<float>(rho.at(hit.material) * cos_inc / (range * range));
    if (w == 0.0f) continue;
    const float* g = fan.gains(static_cast<int>(k));
    float* a = acc.data() + static_cast<size_t>(bin) * stride;
    const Float4 wv = {w, w, w, w};
    for (int b = 0; b < stride; b += 4) {
      Float4 av, gv;
      std::memcpy(&av, a + b, sizeof av);
      std::memcpy(&gv, g + b, sizeof gv);
      av += wv * gv;
      std::memcpy(a + b, &av, sizeof av);
    }
  }
  const double lambda = WavelengthM(p);
  const double echo_constant = p.pulses * EnergyBinS(p) * 1e-3 * DbToLinear(p.tx_power_dbm) *
                               lambda * lambda / (64.0 * M_PI * M_PI * M_PI);
  std::vector<double> energy(radar.matrix_size());
  for (int b = 0; b < p.num_beams; ++b)
    for (int bin = 0; bin < n_bins; ++bin)
      energy[static_cast<size_t>(b) * n_bins + bin] =
          4.0 * echo_constant * static_cast<double>(acc[static_cast<size_t>(bin) * stride + b]);
  return energy;
}

// Random poses over the scene's free cells (anywhere in the cell, altitudes about the flight
// altitude, any heading) plus the cell centres along the axes that the grid cache uses.
void ExpectPacketScanEqualsUnfused(const char* scene_name, int num_poses) {
  const auto model = grid::GridModel::Load(scene_name);
  const std::vector<double> rho = ReflectivityByMaterial(model->spec(), model->soup());
  // No point scatterers: their echo is added after the traced part, by unchanged code.
  const RadarModel radar(test::DefaultFan(), model->rays(), rho);
  const auto& grid = model->grid();
  const auto& free = grid.free_cells();
  ASSERT_FALSE(free.empty());
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  RadarScratch scratch;
  std::vector<double> packet(radar.matrix_size());
  int with_echo = 0;
  for (int n = 0; n < num_poses; ++n) {
    const grid::CellId c = free[rng() % free.size()];
    Eigen::Vector3d at = grid.Centre_m(c);
    double heading = 90.0 * (n % 4);
    if (n % 2 == 1) {  // off the cell centre, off the axes
      at += Eigen::Vector3d(u(rng), u(rng), 0.5 * u(rng)) * grid.cell_m();
      heading = 720.0 * u(rng);
    }
    radar.Scan(at, heading, scratch, packet);  // the scratch is reused from pose to pose
    const std::vector<double> unfused = UnfusedScan(radar, model->rays(), rho, at, heading);
    ASSERT_EQ(std::memcmp(packet.data(), unfused.data(), packet.size() * sizeof(double)), 0)
        << scene_name << ": pose " << n << " at (" << at.transpose() << "), heading " << heading;
    with_echo += *std::max_element(packet.begin(), packet.end()) > 0;
  }
  EXPECT_GT(with_echo, num_poses * 9 / 10);  // the scans see walls, not only free space
}

TEST(RadarPacketScan, EqualsTheUnfusedTracerOnPaperSingle) {
  ExpectPacketScanEqualsUnfused("paper-single", 120);
}

TEST(RadarPacketScan, EqualsTheUnfusedTracerOnWillowgarage) {
  ExpectPacketScanEqualsUnfused("willowgarage", 120);
}

// A beam count whose padded stride is past the register-held kernels (36 beams = 9 blocks of
// 4) and one of a single block go through the other deposit paths.
TEST(RadarPacketScan, EqualsTheUnfusedTracerForOtherBeamCounts) {
  const auto model = test::SmallRoom();
  const std::vector<double> rho = ReflectivityByMaterial(model->spec(), model->soup());
  for (int beams : {3, 36}) {
    scene::RadarParams p;
    p.num_beams = beams;
    p.beam_step_deg = 100.0 / beams;
    const RadarModel radar(std::make_shared<const RadarFan>(p), model->rays(), rho);
    RadarScratch scratch;
    std::vector<double> packet(radar.matrix_size());
    for (int h = 0; h < 5; ++h) {
      const Eigen::Vector3d at = model->grid().Centre_m(model->grid().free_cells()[h * 3]);
      radar.Scan(at, 37.0 * h, scratch, packet);
      const std::vector<double> unfused = UnfusedScan(radar, model->rays(), rho, at, 37.0 * h);
      ASSERT_EQ(std::memcmp(packet.data(), unfused.data(), packet.size() * sizeof(double)), 0)
          << beams << " beams, pose " << h;
      EXPECT_GT(*std::max_element(packet.begin(), packet.end()), 0);
    }
  }
}

}  // namespace
}  // namespace drnsim::sensing
