// Receiver noise of the radar (spec §4, eq. 29): complex Gaussian noise per bin and pulse,
// square-law detected and summed over the N_p pulses; the detection gate and its probability.
//
// A noisy bin is drawn from its exact distribution given the noiseless signal energy E_s
// (total over pulses) and the noise energy per bin and pulse σ² = P_n·T_ED:
//   X = Σ_{p=1..N_p} |√(E_s/N_p) e^{jφ} + n_p|²,  n_p ~ CN(0, σ²) i.i.d.
// A unitary change of basis over the pulses (first vector (1,…,1)/√N_p) maps the signal to
// (√E_s, 0, …, 0) and leaves the noise i.i.d., so
//   X = (√E_s + σ/√2 · Z)² + σ² · Γ(N_p − ½),  Z ~ N(0,1), Γ(a) ~ Gamma(a, 1),
// (the imaginary part of the first pulse's noise and the other N_p − 1 pulses form a
// σ²/2 · χ²_{2N_p−1}), i.e. σ²/2 times a noncentral χ² with 2N_p degrees of freedom and
// noncentrality 2E_s/σ². Mean E_s + N_p σ², variance N_p σ⁴ + 2 E_s σ² (docs/radar.md).
#pragma once

#include <span>

#include "drnsim/core/random.h"
#include "drnsim/scene/scene_spec.h"

namespace drnsim::sensing {

/// P_n (W), from RadarParams::noise_dbm (the noise power over the bandwidth W).
double NoisePowerW(const scene::RadarParams& p);
/// σ² = P_n · T_ED, the mean noise energy of one bin in one pulse (J).
double NoiseEnergyPerPulseJ(const scene::RadarParams& p);
/// N_p · σ², the mean energy of a noise-only bin summed over the pulses (J).
double MeanNoiseBinEnergyJ(const scene::RadarParams& p);
/// The detection gate (spec §4): a beam is a detection only if its peak bin exceeds
/// MeanNoiseBinEnergyJ · 10^(detection_margin_db / 10) (J).
double DetectionThresholdJ(const scene::RadarParams& p);

/// Closed forms of a noisy bin (see the header comment).
inline double NoisyBinMeanJ(double signal_j, double sigma2_j, int pulses) {
  return signal_j + pulses * sigma2_j;
}
inline double NoisyBinVarianceJ2(double signal_j, double sigma2_j, int pulses) {
  return pulses * sigma2_j * sigma2_j + 2.0 * signal_j * sigma2_j;
}

/// A standard normal from `rng`'s bits: the 256-layer ziggurat (Marsaglia & Tsang 2000, with
/// Doornik's independent layer bits and Marsaglia's tail), exact up to the 53-bit uniform.
double ZigguratNormal(RandomStream& rng);
/// Gamma(shape, 1) for shape ≥ 1 (Marsaglia & Tsang 2000, exact rejection).
double GammaVariate(double shape, RandomStream& rng);

/// One exact draw of a noisy bin energy (J): signal_j = E_s (≥ 0, over all pulses),
/// sigma2_j = σ² per pulse.
double DrawNoisyBinJ(double signal_j, double sigma2_j, int pulses, RandomStream& rng);

/// noisy_j[i] = DrawNoisyBinJ(noiseless_j[i], σ², N_p) for i = 0, 1, … in order (the spans
/// may alias). Consumes a fixed pattern of `rng` per bin up to rejections, so one RandomStream
/// key gives one noisy matrix. Allocation-free.
void AddRadarNoise(const scene::RadarParams& p, std::span<const double> noiseless_j,
                   RandomStream& rng, std::span<double> noisy_j);

/// Regularised lower incomplete gamma P(n, x) for an integer shape n ≥ 1.
double RegularisedGammaP(int n, double x);
/// P(X ≤ x_j) for a noisy bin of noiseless energy signal_j: the Poisson mixture
///   Σ_k Pois(k; E_s/σ²) · P(N_p + k, x/σ²)  (noncentral χ², closed form).
double NoisyBinCdf(double x_j, double signal_j, double sigma2_j, int pulses);
/// Probability that a beam with noiseless bin energies `beam_noiseless_j` passes the
/// detection gate: 1 − Π_s P(X_s ≤ DetectionThresholdJ) (bins are independent).
double DetectionProbability(const scene::RadarParams& p, std::span<const double> beam_noiseless_j);

}  // namespace drnsim::sensing
