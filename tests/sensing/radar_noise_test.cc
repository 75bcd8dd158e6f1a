// Radar noise (spec §4, eq. 29): the exact noisy-bin draw against its closed-form moments, its
// CDF (Poisson mixture) and the literal definition (Σ over pulses of |a + n_p|² with
// Box–Muller normals); determinism per RandomStream key; detection probability; r_free.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "drnsim/core/random.h"
#include "drnsim/sensing/radar.h"
#include "drnsim/sensing/radar_noise.h"
#include "drnsim/sensing/radar_wall.h"
#include "radar_test_support.h"
#include "test_support.h"

namespace drnsim::sensing {
namespace {

RandomStream TestStream(uint64_t k) {
  return RandomStream(42, {static_cast<uint64_t>(StreamPurpose::kTest), k});
}

struct Moments {
  double mean = 0, var = 0;
};
Moments MomentsOf(const std::vector<double>& x) {
  Moments m;
  for (double v : x) m.mean += v;
  m.mean /= x.size();
  for (double v : x) m.var += (v - m.mean) * (v - m.mean);
  m.var /= (x.size() - 1);
  return m;
}

// Kolmogorov–Smirnov distance of a sample against a CDF.
template <class Cdf>
double KsDistance(std::vector<double> x, Cdf cdf) {
  std::sort(x.begin(), x.end());
  double d = 0;
  const double n = static_cast<double>(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const double f = cdf(x[i]);
    d = std::max({d, std::abs(f - i / n), std::abs(f - (i + 1) / n)});
  }
  return d;
}

// The literal definition of a noisy bin (eq. 29): Σ_p |√(E_s/N_p) e^{jφ} + n_p|², n_p complex
// Gaussian of variance σ², with RandomStream::Normal (Box–Muller). The oracle.
double LiteralNoisyBin(double signal, double sigma2, int pulses, RandomStream& rng) {
  const double a = std::sqrt(signal / pulses), phi = 1.234;
  const double s = std::sqrt(sigma2 / 2);
  double e = 0;
  for (int k = 0; k < pulses; ++k) {
    const double re = a * std::cos(phi) + s * rng.Normal();
    const double im = a * std::sin(phi) + s * rng.Normal();
    e += re * re + im * im;
  }
  return e;
}

TEST(RadarNoise, ZigguratIsStandardNormal) {
  RandomStream rng = TestStream(1);
  const int n = 400000;
  std::vector<double> x(n);
  for (double& v : x) v = ZigguratNormal(rng);
  const Moments m = MomentsOf(x);
  EXPECT_NEAR(m.mean, 0.0, 5 * std::sqrt(1.0 / n));
  EXPECT_NEAR(m.var, 1.0, 5 * std::sqrt(2.0 / n));
  double tail = 0, k4 = 0;
  for (double v : x) {
    tail += std::abs(v) > 3.0;
    k4 += v * v * v * v;
  }
  EXPECT_NEAR(k4 / n, 3.0, 0.05);
  EXPECT_NEAR(tail / n, 0.0026998, 5 * std::sqrt(0.0027 / n));  // includes the tail layer
  const double ks = KsDistance(x, [](double v) { return 0.5 * std::erfc(-v / std::sqrt(2.0)); });
  EXPECT_LT(ks, 1.63 / std::sqrt(n));  // 1 % level
}

TEST(RadarNoise, GammaVariateMoments) {
  RandomStream rng = TestStream(2);
  for (double a : {1.0, 3.5, 9.5}) {
    const int n = 200000;
    std::vector<double> x(n);
    for (double& v : x) v = GammaVariate(a, rng);
    const Moments m = MomentsOf(x);
    EXPECT_NEAR(m.mean, a, 5 * std::sqrt(a / n)) << a;
    EXPECT_NEAR(m.var, a, 0.03 * a) << a;
    EXPECT_GT(*std::min_element(x.begin(), x.end()), 0.0);
  }
}

TEST(RadarNoise, RegularisedGammaPHandValues) {
  for (double x : {0.1, 1.0, 4.0, 40.0}) {
    EXPECT_NEAR(RegularisedGammaP(1, x), 1 - std::exp(-x), 1e-14);
    EXPECT_NEAR(RegularisedGammaP(2, x), 1 - std::exp(-x) * (1 + x), 1e-14);
    EXPECT_NEAR(RegularisedGammaP(4, x), 1 - std::exp(-x) * (1 + x + x * x / 2 + x * x * x / 6),
                1e-13);
  }
  EXPECT_NEAR(RegularisedGammaP(1000, 1000.0), 0.5 + 1.0 / (3 * std::sqrt(2 * M_PI * 1000)), 1e-4);
  EXPECT_EQ(RegularisedGammaP(3, 0.0), 0.0);
}

// Mean and variance of a noisy bin vs the closed forms E_s + N_p σ², N_p σ⁴ + 2 E_s σ².
TEST(RadarNoise, NoisyBinMomentsMatchClosedForm) {
  const double sigma2 = 1e-20;
  RandomStream rng = TestStream(3);
  for (int pulses : {1, 4}) {
    for (double snr : {0.0, 1.0, 10.0, 1000.0}) {
      const double es = snr * pulses * sigma2;
      const int n = 100000;
      std::vector<double> x(n);
      for (double& v : x) v = DrawNoisyBinJ(es, sigma2, pulses, rng);
      const Moments m = MomentsOf(x);
      const double mean = NoisyBinMeanJ(es, sigma2, pulses);
      const double var = NoisyBinVarianceJ2(es, sigma2, pulses);
      EXPECT_NEAR(m.mean, mean, 5 * std::sqrt(var / n)) << pulses << " " << snr;
      EXPECT_NEAR(m.var, var, 0.04 * var) << pulses << " " << snr;
    }
  }
}

// The draw's distribution equals the closed-form CDF (Poisson mixture of gammas), and a
// sample of the literal definition is indistinguishable from it.
TEST(RadarNoise, NoisyBinDistributionMatchesCdfAndLiteralDefinition) {
  const double sigma2 = 1e-20;
  RandomStream rng = TestStream(4), lit = TestStream(5);
  for (int pulses : {1, 4}) {
    for (double es : {0.0, 3e-20, 4e-19}) {
      const int n = 4000;
      std::vector<double> fast(n), literal(n);
      for (double& v : fast) v = DrawNoisyBinJ(es, sigma2, pulses, rng);
      for (double& v : literal) v = LiteralNoisyBin(es, sigma2, pulses, lit);
      auto cdf = [&](double v) { return NoisyBinCdf(v, es, sigma2, pulses); };
      EXPECT_LT(KsDistance(fast, cdf), 1.63 / std::sqrt(n)) << pulses << " " << es;
      EXPECT_LT(KsDistance(literal, cdf), 1.63 / std::sqrt(n)) << pulses << " " << es;
    }
  }
}

// Spec §4 criterion: mean noise-only bin energy within 2 % of N_p · P_n · T_ED.
TEST(RadarNoise, MeanNoiseOnlyBinEnergyMatchesTheory) {
  const scene::RadarParams p;
  const double expected = p.pulses * 1e-11 * 1e-9;  // −80 dBm = 1e-11 W, T_ED = 1 ns
  EXPECT_NEAR(MeanNoiseBinEnergyJ(p), expected, 1e-32);
  std::vector<double> zero(1250, 0.0), noisy(1250);
  RandomStream rng = TestStream(6);
  double sum = 0;
  const int scans = 200;
  for (int k = 0; k < scans; ++k) {
    AddRadarNoise(p, zero, rng, noisy);
    sum += std::accumulate(noisy.begin(), noisy.end(), 0.0);
  }
  EXPECT_NEAR(sum / (scans * 1250.0), expected, 0.02 * expected);
}

TEST(RadarNoise, NoisyScansAreDeterministicPerStreamKey) {
  const scene::RadarParams p;
  const RangeAngleMatrix clean = test::ScatterersScan({{Eigen::Vector3d(3, 0.2, 0), 1.0, {}}});
  auto noisy = [&](uint64_t seed, uint64_t uav) {
    RandomStream rng(seed, {7, uav, static_cast<uint64_t>(StreamPurpose::kRadarNoise)});
    std::vector<double> out(clean.energy_j.size());
    AddRadarNoise(p, clean.energy_j, rng, out);
    return out;
  };
  EXPECT_EQ(noisy(1, 0), noisy(1, 0));
  EXPECT_NE(noisy(1, 0), noisy(1, 1));
  EXPECT_NE(noisy(1, 0), noisy(2, 0));
  // In place (aliasing spans) gives the same numbers.
  std::vector<double> in_place = clean.energy_j;
  RandomStream rng(1, {7, 0, static_cast<uint64_t>(StreamPurpose::kRadarNoise)});
  AddRadarNoise(p, in_place, rng, in_place);
  EXPECT_EQ(in_place, noisy(1, 0));
}

TEST(RadarNoise, DetectionProbabilityMatchesMonteCarlo) {
  const scene::RadarParams p;
  const double sigma2 = NoiseEnergyPerPulseJ(p);
  std::vector<double> beam(50, 0.0);
  // Noise only: the gate (10 dB over N_p σ²) is practically never passed.
  EXPECT_LT(DetectionProbability(p, beam), 1e-10);
  // A strong echo: always.
  beam[20] = 1e4 * sigma2;
  EXPECT_GT(DetectionProbability(p, beam), 1 - 1e-12);
  // Near the gate: P_d ≈ ½; compare with AddRadarNoise draws of the same beam.
  beam[20] = 36.0 * sigma2;
  const double pd = DetectionProbability(p, beam);
  EXPECT_GT(pd, 0.2);
  EXPECT_LT(pd, 0.8);
  RandomStream rng = TestStream(8);
  std::vector<double> out(50);
  const int n = 20000;
  int hits = 0;
  for (int k = 0; k < n; ++k) {
    AddRadarNoise(p, beam, rng, out);
    hits += *std::max_element(out.begin(), out.end()) > DetectionThresholdJ(p);
  }
  EXPECT_NEAR(static_cast<double>(hits) / n, pd, 4 * std::sqrt(pd * (1 - pd) / n));
}

TEST(RadarNoise, FreeRangeIsTheLastRangeDetectedWithP99) {
  const scene::RadarParams p;
  const RadarFan& fan = *test::DefaultFan();
  const double r_free = FreeRangeM(fan, 0.3);
  EXPECT_GT(r_free, 0.0);
  EXPECT_LE(r_free, MaxRangeM(p));
  // A weaker radar (−20 dB transmit power) is not capped by the max range: the wall is seen
  // with P_d ≥ 0.99 at r_free and not 1 cm further.
  scene::RadarParams weak = p;
  weak.tx_power_dbm = -15.0;
  const RadarFan weak_fan(weak);
  const double r = FreeRangeM(weak_fan, 0.3);
  ASSERT_GT(r, 0.5);
  ASSERT_LT(r, MaxRangeM(p) - 0.1);
  EXPECT_GE(WallDetectionProbability(weak_fan, PlaneWall{r, 0, 0.3}), 0.99);
  EXPECT_LT(WallDetectionProbability(weak_fan, PlaneWall{r + kFreeRangeStepM, 0, 0.3}), 0.99);
  // More reflective walls are seen further.
  EXPECT_GE(FreeRangeM(weak_fan, 0.9), r);
  // Peak-bin SNR falls as 1/R² at normal incidence (the beam spot is inside one bin): −6 dB
  // per doubling, which is where r_free comes from.
  std::vector<double> b1(50), b2(50);
  FanPlaneBeamResponse(fan, PlaneWall{1.0, 0, 0.3}, 12, b1);
  FanPlaneBeamResponse(fan, PlaneWall{2.0, 0, 0.3}, 12, b2);
  EXPECT_NEAR(10 * std::log10(*std::max_element(b1.begin(), b1.end()) /
                              *std::max_element(b2.begin(), b2.end())),
              6.02, 0.1);
}

}  // namespace
}  // namespace drnsim::sensing
