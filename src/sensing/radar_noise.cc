#include "drnsim/sensing/radar_noise.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "drnsim/core/error.h"
#include "drnsim/sensing/radar.h"

namespace drnsim::sensing {
namespace {

// ---- 256-layer ziggurat for exp(−x²/2) (Marsaglia & Tsang 2000; the layout of Doornik 2005
// and of rand_distr: layer i is [0, x_i] × [f(x_i), f(x_{i+1})], the base layer carries the
// tail beyond R) ---------------------------------------------------------------------------
constexpr int kLayers = 256;
constexpr double kTailStart = 3.6541528853610088;  // R = x_1
constexpr double kLayerArea = 0.00492867323399;    // V, area of every layer

struct ZigguratTables {
  double x[kLayers + 1];
  double f[kLayers + 1];
};

const ZigguratTables& Tables() {
  static const ZigguratTables tables = [] {
    ZigguratTables t;
    auto f = [](double x) { return std::exp(-0.5 * x * x); };
    t.x[0] = kLayerArea / f(kTailStart);
    t.x[1] = kTailStart;
    for (int i = 2; i < kLayers; ++i)
      t.x[i] = std::sqrt(-2.0 * std::log(kLayerArea / t.x[i - 1] + f(t.x[i - 1])));
    t.x[kLayers] = 0.0;
    for (int i = 0; i <= kLayers; ++i) t.f[i] = f(t.x[i]);
    return t;
  }();
  return tables;
}

// Uniform on [0, 1) from the top 53 bits. Through int64: < 2^53 fits, and a signed
// conversion is one instruction where an unsigned one is a branchy sequence on x86-64.
inline double Unit53(uint64_t bits) {
  return static_cast<double>(static_cast<int64_t>(bits >> 11)) * 0x1.0p-53;
}
// Uniform on (0, 1].
inline double Unit53Open0(uint64_t bits) {
  return (static_cast<double>(static_cast<int64_t>(bits >> 11)) + 1.0) * 0x1.0p-53;
}

// Templates over the bit source (a RandomStream) so that the fast paths inline.
template <class Bits>
double Normal(const ZigguratTables& t, Bits& bits);

// The ziggurat after the rectangle test failed for layer i and x = u·x_i: the tail (i = 0) or
// the wedge test, then a fresh draw if rejected. Out of line: taken for ≈ 1 % of the draws.
template <class Bits>
[[gnu::noinline]] double NormalContinue(const ZigguratTables& t, Bits& bits, int i, double u,
                                        double x) {
  if (i == 0) {
    // Tail beyond R (Marsaglia 1964): x = R − ln(U1)/R accepted if −2 ln U2 ≥ (ln(U1)/R)².
    double xt, y;
    do {
      xt = std::log(Unit53Open0(bits.NextU64())) / kTailStart;
      y = std::log(Unit53Open0(bits.NextU64()));
    } while (-2.0 * y < xt * xt);
    return u < 0 ? xt - kTailStart : kTailStart - xt;
  }
  if (t.f[i + 1] + (t.f[i] - t.f[i + 1]) * Unit53(bits.NextU64()) < std::exp(-0.5 * x * x))
    return x;
  return Normal(t, bits);
}

// One ziggurat step: accept inside the layer's rectangle under the curve, else continue.
template <class Bits>
inline double NormalInline(const ZigguratTables& t, Bits& bits) {
  const uint64_t b = bits.NextU64();
  const int i = static_cast<int>(b & 0xff);  // layer: bits 0–7
  const double u = 2.0 * Unit53(b) - 1.0;    // [−1, 1): bits 11–63
  const double x = u * t.x[i];
  if (std::abs(x) < t.x[i + 1]) [[likely]]
    return x;
  // The slow path works on a copy, so that the caller's generator never has its address
  // taken and its state can stay in registers.
  Bits copy = bits;
  const double r = NormalContinue(t, copy, i, u, x);
  bits = copy;
  return r;
}

template <class Bits>
double Normal(const ZigguratTables& t, Bits& bits) {
  return NormalInline(t, bits);
}

template <class Bits>
double Gamma(double d, double c, const ZigguratTables& t, Bits& bits);

// Marsaglia–Tsang after the squeeze failed for (x², v, u): the log test, then a fresh draw.
template <class Bits>
[[gnu::noinline]] double GammaContinue(double d, double c, const ZigguratTables& t, Bits& bits,
                                       double x2, double v, double u) {
  if (v > 0.0 && std::log(u) < 0.5 * x2 + d * (1.0 - v + std::log(v))) return d * v;
  return Gamma(d, c, t, bits);
}

// Marsaglia–Tsang for shape a ≥ 1, with d = a − 1/3 and c = 1/√(9d) precomputed: x ~ N(0,1),
// w = 1 + c x (rejected if ≤ 0), v = w³, u ~ U(0,1]; accept d·v iff ln u < h, with
// h = x²/2 + d (1 − v + ln v).
//
// Squeeze, tighter than Marsaglia–Tsang's universal 1 − 0.0331 x⁴ (which sends ≈ 10 % of the
// draws to two logarithms for a = 3.5): with t = c x and 9 d c² = 1,
//   h/d = 4.5 t² + 1 − (1+t)³ + 3 ln(1+t) = 3 [ln(1+t) − (t − t²/2 + t³/3)],
// and ln(1+t) ≥ t − t²/2 + t³/3 − t⁴/4 for t ≥ 0 (the difference has derivative
// t⁴/(1+t) ≥ 0), while for −½ ≤ t < 0 the tail of the series is ≥ −|t|⁵/(5(1−|t|)) ≥ −0.4|t|⁵.
// Hence h ≥ −d t⁴ (0.75 + 1.2 max(−t, 0)) =: h₋ for t ≥ −½, and since e^h ≥ 1 + h ≥ 1 + h₋,
// u < 1 + h₋ implies acceptance. Everything else goes to the exact log test.
template <class Bits>
inline double GammaInline(double d, double c, const ZigguratTables& t, Bits& bits) {
  const double x = NormalInline(t, bits);
  const double tc = c * x;
  const double w = 1.0 + tc;
  const double v = w * w * w;
  const double u = Unit53Open0(bits.NextU64());
  const double t2 = tc * tc;
  // 1.2 max(−t, 0) = 0.6 (|t| − t), written without a (sign-dependent, unpredictable) branch.
  if (w >= 0.5 && u < 1.0 - d * t2 * t2 * (0.75 + 0.6 * (std::abs(tc) - tc))) [[likely]]
    return d * v;
  Bits copy = bits;  // see NormalInline
  const double r = GammaContinue(d, c, t, copy, x * x, w > 0.0 ? v : 0.0, u);
  bits = copy;
  return r;
}

template <class Bits>
double Gamma(double d, double c, const ZigguratTables& t, Bits& bits) {
  return GammaInline(d, c, t, bits);
}

// The per-bin draw of radar_noise.h: X = (√E_s + σ/√2 · Z)² + σ² Γ(N_p − ½); for N_p = 1,
// Γ(½) = Z'²/2.
struct NoiseDraw {
  double sigma2;
  double half_sigma;  // σ/√2
  int pulses;
  double d, c;  // Marsaglia–Tsang constants of Γ(N_p − ½)

  NoiseDraw(double sigma2_j, int num_pulses)
      : sigma2(sigma2_j), half_sigma(std::sqrt(0.5 * sigma2_j)), pulses(num_pulses) {
    DRNSIM_DEMAND(num_pulses >= 1 && sigma2_j >= 0);
    d = (pulses - 0.5) - 1.0 / 3.0;
    c = 1.0 / std::sqrt(9.0 * d);
  }
  template <class Bits>
  double operator()(double signal_j, const ZigguratTables& t, Bits& bits) const {
    // Noiseless energies are ≥ 0 (AddRadarNoise checks); the ternary became a branch.
    const double amplitude = std::sqrt(signal_j);
    const double re = amplitude + half_sigma * NormalInline(t, bits);
    double rest;
    if (pulses == 1) [[unlikely]] {
      const double im = half_sigma * NormalInline(t, bits);
      rest = im * im;
    } else {
      rest = sigma2 * GammaInline(d, c, t, bits);
    }
    return re * re + rest;
  }
};

}  // namespace

double NoisePowerW(const scene::RadarParams& p) { return 1e-3 * DbToLinear(p.noise_dbm); }
double NoiseEnergyPerPulseJ(const scene::RadarParams& p) { return NoisePowerW(p) * EnergyBinS(p); }
double MeanNoiseBinEnergyJ(const scene::RadarParams& p) {
  return p.pulses * NoiseEnergyPerPulseJ(p);
}
double DetectionThresholdJ(const scene::RadarParams& p) {
  return MeanNoiseBinEnergyJ(p) * DbToLinear(p.detection_margin_db);
}

double ZigguratNormal(RandomStream& rng) { return Normal(Tables(), rng); }

double GammaVariate(double shape, RandomStream& rng) {
  DRNSIM_DEMAND(shape >= 1.0);
  const double d = shape - 1.0 / 3.0;
  return Gamma(d, 1.0 / std::sqrt(9.0 * d), Tables(), rng);
}

double DrawNoisyBinJ(double signal_j, double sigma2_j, int pulses, RandomStream& rng) {
  return NoiseDraw(sigma2_j, pulses)(signal_j, Tables(), rng);
}

void AddRadarNoise(const scene::RadarParams& p, std::span<const double> noiseless_j,
                   RandomStream& rng, std::span<double> noisy_j) {
  DRNSIM_DEMAND(noiseless_j.size() == noisy_j.size());
  const ZigguratTables& t = Tables();
  const NoiseDraw draw(NoiseEnergyPerPulseJ(p), p.pulses);
  const size_t n = noiseless_j.size();
  for (size_t i = 0; i < n; ++i) DRNSIM_DEMAND(noiseless_j[i] >= 0.0);
  RandomStream local = rng;  // a copy whose address is never taken: state in registers
  for (size_t i = 0; i < n; ++i) noisy_j[i] = draw(noiseless_j[i], t, local);
  rng = local;
}

double RegularisedGammaP(int n, double x) {
  DRNSIM_DEMAND(n >= 1);
  if (!(x > 0)) return 0.0;
  const double log_x = std::log(x);
  if (x < n + 1.0) {
    // P(n, x) = e^{−x} x^n / n! · Σ_{m≥0} x^m / ((n+1)…(n+m)); the ratio x/(n+m) < 1.
    double term = 1.0, sum = 1.0;
    for (int m = 1; m < 100000; ++m) {
      term *= x / (n + m);
      sum += term;
      if (term < 1e-17 * sum) break;
    }
    return std::min(1.0, std::exp(-x + n * log_x - std::lgamma(n + 1.0)) * sum);
  }
  // Q(n, x) = e^{−x} Σ_{k<n} x^k/k! = e^{−x} x^{n−1}/(n−1)! · Σ_j (n−1)…(n−j) / x^j.
  double term = 1.0, sum = 1.0;
  for (int j = 1; j < n; ++j) {
    term *= (n - j) / x;
    sum += term;
    if (term < 1e-17 * sum) break;
  }
  return std::max(0.0,
                  1.0 - std::exp(-x + (n - 1) * log_x - std::lgamma(static_cast<double>(n))) * sum);
}

double NoisyBinCdf(double x_j, double signal_j, double sigma2_j, int pulses) {
  DRNSIM_DEMAND(sigma2_j > 0 && pulses >= 1);
  const double y = x_j / sigma2_j;
  const double mu = std::max(signal_j, 0.0) / sigma2_j;  // Poisson mean of the mixture
  if (mu == 0.0) return RegularisedGammaP(pulses, y);
  // X/σ² ~ Gamma(N_p + K, 1), K ~ Poisson(μ): sum K over μ ± 12√μ (+ 30), where all but
  // ≲ 1e-25 of the Poisson mass lies.
  const double spread = 12.0 * std::sqrt(mu) + 30.0;
  const int k_lo = static_cast<int>(std::max(0.0, std::floor(mu - spread)));
  const int k_hi = static_cast<int>(std::ceil(mu + spread));
  const double log_mu = std::log(mu);
  double cdf = 0.0;
  for (int k = k_lo; k <= k_hi; ++k) {
    const double w = std::exp(-mu + k * log_mu - std::lgamma(k + 1.0));
    const double g = RegularisedGammaP(pulses + k, y);
    cdf += w * g;
    // P(n, y) falls with n and the remaining weights sum to ≤ 1: the rest adds < g.
    if (g < 1e-20) break;
  }
  return std::clamp(cdf, 0.0, 1.0);
}

double DetectionProbability(const scene::RadarParams& p, std::span<const double> beam_noiseless_j) {
  const double threshold = DetectionThresholdJ(p);
  const double sigma2 = NoiseEnergyPerPulseJ(p);
  double none = 1.0;  // probability that no bin exceeds the threshold
  for (double e : beam_noiseless_j) none *= NoisyBinCdf(threshold, e, sigma2, p.pulses);
  return 1.0 - none;
}

}  // namespace drnsim::sensing
