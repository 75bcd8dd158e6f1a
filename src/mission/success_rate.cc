#include "drnsim/mission/success_rate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "drnsim/core/error.h"

namespace drnsim::mission {

double StudentT975(int dof) {
  // Table for small dof, then the Cornish–Fisher expansion (error < 1e-4 for dof ≥ 30).
  static constexpr double kTable[] = {0,     12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365,
                                      2.306, 2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
                                      2.120, 2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069,
                                      2.064, 2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  DRNSIM_DEMAND(dof >= 1);
  if (dof <= 30) return kTable[dof];
  const double z = 1.959963984540054, n = dof;
  const double z3 = z * z * z, z5 = z3 * z * z;
  return z + (z3 + z) / (4 * n) + (5 * z5 + 16 * z3 + 3 * z) / (96 * n * n);
}

MeanCi MeanWithCi(std::span<const double> v, bool clip_unit) {
  MeanCi r;
  if (v.empty()) return r;
  double sum = 0;
  for (double x : v) sum += x;
  r.mean = sum / static_cast<double>(v.size());
  if (v.size() < 2) {
    r.lo = r.hi = r.mean;
    return r;
  }
  double ss = 0;
  for (double x : v) ss += (x - r.mean) * (x - r.mean);
  const double sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
  const double half =
      StudentT975(static_cast<int>(v.size()) - 1) * sd / std::sqrt(double(v.size()));
  r.lo = r.mean - half;
  r.hi = r.mean + half;
  if (clip_unit) {
    r.lo = std::clamp(r.lo, 0.0, 1.0);
    r.hi = std::clamp(r.hi, 0.0, 1.0);
  }
  return r;
}

std::vector<double> CumulativeSrContribution(std::span<const int> khat, int steps) {
  std::vector<double> out(khat.size(), 0.0);
  size_t first = khat.size();
  for (size_t e = 0; e < khat.size(); ++e)
    if (khat[e] >= 1) {
      first = e;
      break;
    }
  for (size_t e = first; e < khat.size(); ++e)
    out[e] = e == first ? double(steps - khat[e] + 1) / steps : 1.0;
  return out;
}

std::vector<double> PerEpisodeSrContribution(std::span<const int> khat, int steps) {
  std::vector<double> out(khat.size(), 0.0);
  for (size_t e = 0; e < khat.size(); ++e)
    if (khat[e] >= 1) out[e] = double(steps - khat[e] + 1) / steps;
  return out;
}

SrCurves ComputeSr(const std::vector<std::vector<int>>& khat, int steps) {
  SrCurves c;
  if (khat.empty()) return c;
  const size_t ne = khat[0].size();
  std::vector<std::vector<double>> cum, per;
  for (const auto& k : khat) {
    DRNSIM_DEMAND(k.size() == ne);
    cum.push_back(CumulativeSrContribution(k, steps));
    per.push_back(PerEpisodeSrContribution(k, steps));
  }
  double ksum = 0;
  long kn = 0;
  std::vector<double> col(khat.size());
  for (size_t e = 0; e < ne; ++e) {
    for (size_t r = 0; r < khat.size(); ++r) col[r] = cum[r][e];
    c.cumulative.push_back(MeanWithCi(col));
    for (size_t r = 0; r < khat.size(); ++r) col[r] = per[r][e];
    c.per_episode.push_back(MeanWithCi(col));
    int succ = 0;
    for (size_t r = 0; r < khat.size(); ++r)
      if (khat[r][e] >= 1) {
        ++succ;
        ksum += khat[r][e];
        ++kn;
      }
    c.success_fraction.push_back(double(succ) / double(khat.size()));
  }
  c.mean_khat = kn ? ksum / double(kn) : std::numeric_limits<double>::quiet_NaN();
  return c;
}

}  // namespace drnsim::mission
