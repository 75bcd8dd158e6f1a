#include "drnsim/sensing/radar_noise.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#endif

#include "drnsim/core/error.h"
#include "drnsim/sensing/radar.h"

namespace drnsim::sensing {
namespace {

// ---- 1024-layer ziggurat for exp(−x²/2) (Marsaglia & Tsang 2000; the layout of Doornik 2005
// and of rand_distr: layer i is [0, x_i] × [f(x_i), f(x_{i+1})], the base layer carries the
// tail beyond R) ---------------------------------------------------------------------------
//
// R and V solve V = R f(R) + ∫_R^∞ f and x_{N−1} (1 − f(x_{N−1})) = V for N = 1024 layers
// (computed to 50 digits with mpmath; the recursion below closes to 1e-15). With 1024 layers
// 0.43 % of the draws leave the rectangles (1.5 % with 256), which matters for the vector
// kernel: a draw that leaves them is completed by scalar code.
constexpr int kLayers = 1024;
constexpr uint64_t kLayerMask = kLayers - 1;             // layer: bits 0–9
constexpr double kTailStart = 4.0388498461095045227;     // R = x_1
constexpr double kLayerArea = 0.0012263246463530880729;  // V, area of every layer

struct ZigguratTables {
  // {x_i, x_{i+1}}: the rectangle's width and the test bound, one 16-byte load per lane.
  alignas(64) double pair[kLayers][2];
  double f[kLayers + 1];  // f(x_i)
};

const ZigguratTables& Tables() {
  static const ZigguratTables tables = [] {
    ZigguratTables t;
    auto f = [](double x) { return std::exp(-0.5 * x * x); };
    double x[kLayers + 1];
    x[0] = kLayerArea / f(kTailStart);
    x[1] = kTailStart;
    for (int i = 2; i < kLayers; ++i)
      x[i] = std::sqrt(-2.0 * std::log(kLayerArea / x[i - 1] + f(x[i - 1])));
    x[kLayers] = 0.0;
    for (int i = 0; i < kLayers; ++i) {
      t.pair[i][0] = x[i];
      t.pair[i][1] = x[i + 1];
    }
    for (int i = 0; i <= kLayers; ++i) t.f[i] = f(x[i]);
    return t;
  }();
  return tables;
}

constexpr uint64_t kOneBits = 0x3FF0000000000000ULL;  // 1.0
constexpr uint64_t kFractionMask = (1ULL << 52) - 1;

inline double BitsToDouble(uint64_t b) {
  double d;
  std::memcpy(&d, &b, sizeof d);
  return d;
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
// Uniform on [−1, 1) from bits 11–63 (53 bits), m·2⁻⁵² − 1 for m = bits >> 11. Exact: the
// product is, and so is the difference (the result needs at most 53 significant bits). The
// vector kernels compute the same number without an integer conversion (which SIMD lacks
// before AVX-512): D = 1 + r·2⁻⁵², r = bits 11–62, then D − 2 or D − 1 by bit 63, both exact.
inline double SignedUnit(uint64_t bits) { return 2.0 * Unit53(bits) - 1.0; }
// Uniform on (0, 1] from bits 12–63: 2 − D, D = 1 + r·2⁻⁵² (exact).
inline double Unit52Open0(uint64_t bits) { return 2.0 - BitsToDouble((bits >> 12) | kOneBits); }

// Templates over the bit source (a RandomStream) so that the fast paths inline.
template <class Bits>
double Normal(const ZigguratTables& t, Bits& bits);

// The ziggurat after the rectangle test failed for layer i and x = u·x_i: the tail (i = 0) or
// the wedge test, then a fresh draw if rejected. Out of line: taken for 0.43 % of the draws.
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

// One ziggurat step from the 64 bits `b`: accept inside the layer's rectangle under the curve,
// else continue with more bits from `bits`.
template <class Bits>
inline double NormalFromBits(const ZigguratTables& t, uint64_t b, Bits& bits) {
  const int i = static_cast<int>(b & kLayerMask);
  const double u = SignedUnit(b);
  const double x = u * t.pair[i][0];
  if (std::abs(x) < t.pair[i][1]) [[likely]]
    return x;
  // The slow path works on a copy, so that the caller's generator never has its address
  // taken and its state can stay in registers.
  Bits copy = bits;
  const double r = NormalContinue(t, copy, i, u, x);
  bits = copy;
  return r;
}

template <class Bits>
inline double NormalInline(const ZigguratTables& t, Bits& bits) {
  const uint64_t b = bits.NextU64();
  return NormalFromBits(t, b, bits);
}

template <class Bits>
double Normal(const ZigguratTables& t, Bits& bits) {
  return NormalInline(t, bits);
}

// ---- Marsaglia–Tsang for shape a ≥ 1 -----------------------------------------------------
// With d = a − 1/3, c = 1/√(9d): x ~ N(0,1), w = 1 + c x (rejected if ≤ 0), v = w³,
// u ~ U(0,1]; accept d·v iff ln u < h, h = x²/2 + d (1 − v + ln v).
//
// With t = c x (so 9 d c² = 1): h = 3d g(t), g(t) = ln(1+t) − (t − t²/2 + t³/3).
//  - Lower bound (the squeeze, t ≥ −½): for t ≥ 0, ln(1+t) ≥ t − t²/2 + t³/3 − t⁴/4 + t⁵/5 − t⁶/6
//    (Taylor, the remainder is ≥ 0), so g ≥ −t⁴/4 + t⁵/5 − t⁶/6; for t = −s, 0 < s ≤ ½,
//    g = −Σ_{k≥4} s^k/k ≥ −s⁴/4 − s⁵/5 − s⁶/(6(1−s)) ≥ −s⁴/4 − s⁵/5 − s⁶/3. Both give
//      h ≥ h₋ = −d t⁴ (0.75 − 0.6 t + t²),
//    and e^h ≥ 1 + h ≥ 1 + h₋: u < 1 + h₋ accepts. 1.28 % of the a = 3.5 draws fail this
//    (the exact test rejects 0.93 %).
//  - Upper bound (quick rejection, any t > −1): ln(1+t) ≤ t − t²/2 + t³/3 − t⁴/4 + t⁵/5 (the
//    remainder is ≤ 0), so h ≤ h₊ = −d t⁴ (0.75 − 0.6 t); for h₊ ≤ 0, e^h ≤ e^{h₊} ≤
//    1 + h₊ + h₊²/2, so u ≥ 1 + h₊ (1 + h₊/2) rejects (when h₊ > 0 the bound exceeds 1 ≥ u and
//    never rejects). It catches 0.72 % of the 0.93 %, so 0.5 % of the draws take logarithms.
// Accepted samples are exactly those of the test ln u < h.
template <class Bits>
double GammaFrom(double d, double c, const ZigguratTables& t, Bits& bits, double x, double u) {
  for (;;) {
    const double tc = c * x;
    const double w = 1.0 + tc;
    const double v = w * w * w;
    if (w >= 0.5) {
      const double t2 = tc * tc;
      const double dt4 = d * (t2 * t2);
      if (u < 1.0 - dt4 * ((0.75 - 0.6 * tc) + t2)) return d * v;
      const double hp = -dt4 * (0.75 - 0.6 * tc);
      if (u < 1.0 + hp * (1.0 + 0.5 * hp) &&
          std::log(u) < 0.5 * x * x + d * (1.0 - v + std::log(v)))
        return d * v;
    } else if (w > 0.0 && std::log(u) < 0.5 * x * x + d * (1.0 - v + std::log(v))) {
      return d * v;
    }
    x = NormalInline(t, bits);
    u = Unit53Open0(bits.NextU64());
  }
}

template <class Bits>
[[gnu::noinline]] double GammaContinue(double d, double c, const ZigguratTables& t, Bits& bits,
                                       double x, double u) {
  return GammaFrom(d, c, t, bits, x, u);
}

template <class Bits>
inline double GammaInline(double d, double c, const ZigguratTables& t, Bits& bits) {
  const double x = NormalInline(t, bits);
  const double u = Unit53Open0(bits.NextU64());
  const double tc = c * x;
  const double w = 1.0 + tc;
  const double t2 = tc * tc;
  if (w >= 0.5 && u < 1.0 - d * (t2 * t2) * ((0.75 - 0.6 * tc) + t2)) [[likely]]
    return d * (w * w * w);
  Bits copy = bits;  // see NormalFromBits
  const double r = GammaContinue(d, c, t, copy, x, u);
  bits = copy;
  return r;
}

// The per-bin draw of radar_noise.h, one bin at a time: X = (√E_s + σ/√2 · Z)² + σ² Γ(N_p − ½);
// for N_p = 1, Γ(½) = Z'²/2.
struct ScalarDraw {
  double sigma2;
  double half_sigma;  // σ/√2
  int pulses;
  double d, c;  // Marsaglia–Tsang constants of Γ(N_p − ½)

  ScalarDraw(double sigma2_j, int num_pulses)
      : sigma2(sigma2_j), half_sigma(std::sqrt(0.5 * sigma2_j)), pulses(num_pulses) {
    DRNSIM_DEMAND(num_pulses >= 1 && sigma2_j >= 0);
    d = (pulses - 0.5) - 1.0 / 3.0;
    c = 1.0 / std::sqrt(9.0 * d);
  }
  template <class Bits>
  double operator()(double signal_j, const ZigguratTables& t, Bits& bits) const {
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

// ---- Whole matrices, four bins at a time (N_p ≥ 2) ----------------------------------------
//
// Bins are taken in blocks of four; lane l of a block is bin first + l. Each block takes one
// 64-bit number per lane from each of three steps of four independent xoshiro256++ lanes:
//   z: Z (the real part of the signal's pulse), layer bits 0–9, fraction bits 11–63;
//   g: the normal of Marsaglia–Tsang's Γ(N_p − ½), likewise;
//   u: Marsaglia–Tsang's uniform, bits 12–63.
// The fast path (both normals inside their rectangles, w ≥ 1/2 and the squeeze) is pure
// arithmetic; a lane that leaves it is recorded and completed afterwards by CompleteLanes,
// in block order, with the very same bits and then with numbers from the caller's stream:
// the exact ziggurat and Marsaglia–Tsang, as in the scalar draw. About 4 % of the lanes do.
// The padding lanes of a last partial block are drawn and discarded.

// √E_s as the AVX2 kernel takes it (max(E_s, 0), NaN → 0, then the root); E_s < 0 is rejected
// after the draw.
inline double ClampedSqrt(double es) { return std::sqrt(es > 0.0 ? es : 0.0); }

struct BlockConstants {
  double sigma2, half_sigma, d, c, d_sigma2;
};

struct alignas(32) PendingBlock {
  uint64_t z_bits[4], g_bits[4], u_bits[4];
  double signal_j[4];
  size_t first;   // bin of lane 0
  uint32_t done;  // bit l: lane l is final (fast path, or padding)
};
constexpr int kMaxPending = 16;

[[gnu::noinline]] void CompleteLanes(const PendingBlock* blocks, int n_blocks,
                                     const BlockConstants& k, RandomStream& rng, double* out) {
  const ZigguratTables& t = Tables();
  for (int b = 0; b < n_blocks; ++b) {
    const PendingBlock& p = blocks[b];
    for (uint32_t todo = ~p.done & 0xFu; todo != 0; todo &= todo - 1) {
      const int l = std::countr_zero(todo);
      const double z = NormalFromBits(t, p.z_bits[l], rng);
      const double x = NormalFromBits(t, p.g_bits[l], rng);
      const double g = GammaFrom(k.d, k.c, t, rng, x, Unit52Open0(p.u_bits[l]));
      const double re = ClampedSqrt(p.signal_j[l]) + k.half_sigma * z;
      out[p.first + static_cast<size_t>(l)] = re * re + k.sigma2 * g;
    }
  }
}

// The lanes' generators: s[word][lane], seeded lane by lane from 16 numbers of `rng`, each
// through SplitMix64 (so that no lane state is a plain run of the caller's outputs).
struct LaneSeeds {
  alignas(32) uint64_t s[4][4];
  explicit LaneSeeds(RandomStream& rng) {
    for (int lane = 0; lane < 4; ++lane) {
      for (int w = 0; w < 4; ++w) {
        uint64_t x = rng.NextU64();
        s[w][lane] = SplitMix64(x);
      }
      if ((s[0][lane] | s[1][lane] | s[2][lane] | s[3][lane]) == 0) s[0][lane] = 1;  // never 0
    }
  }
};

inline uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

// The portable kernel's generators: the AVX2 kernel's four lanes, one lane at a time (the
// integers are the same whatever the instructions).
struct PortableLanes {
  uint64_t s[4][4];
  explicit PortableLanes(const LaneSeeds& seeds) { std::memcpy(s, seeds.s, sizeof s); }
  void Next(uint64_t out[4]) {
    for (int l = 0; l < 4; ++l) {
      uint64_t& s0 = s[0][l];
      uint64_t& s1 = s[1][l];
      uint64_t& s2 = s[2][l];
      uint64_t& s3 = s[3][l];
      out[l] = Rotl(s0 + s3, 23) + s0;
      const uint64_t t = s1 << 17;
      s2 ^= s0;
      s3 ^= s1;
      s1 ^= s2;
      s0 ^= s3;
      s2 ^= t;
      s3 = Rotl(s3, 45);
    }
  }
};

#if defined(__GNUC__)
// Two doubles (lanes l, l + 1) with GCC vector extensions: SSE2 on x86-64, NEON on AArch64,
// elementwise elsewhere. The same operations as the AVX2 kernel, in the same order.
using F64x2 = double __attribute__((vector_size(16)));
using I64x2 = int64_t __attribute__((vector_size(16)));
using U64x2 = uint64_t __attribute__((vector_size(16)));

template <class To, class From>
inline To BitCast(From v) {
  static_assert(sizeof(To) == sizeof(From));
  To r;
  std::memcpy(&r, &v, sizeof r);
  return r;
}

// SignedUnit of both lanes: D − (bit 63 ? 1 : 2).
inline F64x2 SignedUnit2(U64x2 b) {
  const F64x2 one_plus = BitCast<F64x2>(((b >> 11) & kFractionMask) | kOneBits);
  const I64x2 top = BitCast<I64x2>(b) >> 63;  // −1 where bit 63 is set
  const F64x2 sub = BitCast<F64x2>((top & BitCast<I64x2>(F64x2{1.0, 1.0})) |
                                   (~top & BitCast<I64x2>(F64x2{2.0, 2.0})));
  return one_plus - sub;
}

inline F64x2 Abs2(F64x2 x) { return BitCast<F64x2>(BitCast<U64x2>(x) & 0x7FFFFFFFFFFFFFFFULL); }

// Lanes l, l + 1 of a block: fills res[l], res[l + 1]; returns their done bits (0–3).
inline uint32_t PortablePair(const BlockConstants& k, const ZigguratTables& t,
                             const PendingBlock& p, int l, double* res, I64x2& bad) {
  U64x2 bz, bg, bu;
  std::memcpy(&bz, p.z_bits + l, sizeof bz);
  std::memcpy(&bg, p.g_bits + l, sizeof bg);
  std::memcpy(&bu, p.u_bits + l, sizeof bu);
  F64x2 es;
  std::memcpy(&es, p.signal_j + l, sizeof es);
  const double* pz0 = t.pair[bz[0] & kLayerMask];
  const double* pz1 = t.pair[bz[1] & kLayerMask];
  const double* pg0 = t.pair[bg[0] & kLayerMask];
  const double* pg1 = t.pair[bg[1] & kLayerMask];
  const F64x2 xz = SignedUnit2(bz) * F64x2{pz0[0], pz1[0]};
  const F64x2 xg = SignedUnit2(bg) * F64x2{pg0[0], pg1[0]};
  const F64x2 tc = k.c * xg;
  const F64x2 w = 1.0 + tc;
  const F64x2 v = (w * w) * w;
  const F64x2 u = 2.0 - BitCast<F64x2>((bu >> 12) | kOneBits);
  const F64x2 t2 = tc * tc;
  const F64x2 squeeze = 1.0 - (k.d * (t2 * t2)) * ((0.75 - 0.6 * tc) + t2);
  const auto ok = (Abs2(xz) < F64x2{pz0[1], pz1[1]}) & (Abs2(xg) < F64x2{pg0[1], pg1[1]}) &
                  (w >= 0.5) & (u < squeeze);
  bad |= !(es >= 0.0);
  const F64x2 clamped = BitCast<F64x2>(BitCast<I64x2>(es) & (es > 0.0));  // ClampedSqrt
  const F64x2 amp = {std::sqrt(clamped[0]), std::sqrt(clamped[1])};
  const F64x2 re = amp + k.half_sigma * xz;
  const F64x2 r = re * re + k.d_sigma2 * v;
  std::memcpy(res + l, &r, sizeof r);
  return static_cast<uint32_t>((ok[0] & 1) | ((ok[1] & 1) << 1));
}
#endif

// One block: fills res[0..4) and `pending` (bits, signal); returns the done mask.
inline uint32_t PortableBlock(const BlockConstants& k, const ZigguratTables& t,
                              PortableLanes& lanes, const double* signal, double* res,
                              PendingBlock& pending, bool& bad) {
  lanes.Next(pending.z_bits);
  lanes.Next(pending.g_bits);
  lanes.Next(pending.u_bits);
  std::copy_n(signal, 4, pending.signal_j);
#if defined(__GNUC__)
  I64x2 bad2 = {0, 0};
  const uint32_t done =
      PortablePair(k, t, pending, 0, res, bad2) | PortablePair(k, t, pending, 2, res, bad2) << 2;
  bad = bad || (bad2[0] | bad2[1]) != 0;
  return done;
#else
  uint32_t done = 0;
  for (int l = 0; l < 4; ++l) {
    const double es = signal[l];
    bad = bad || !(es >= 0.0);
    const uint64_t bz = pending.z_bits[l], bg = pending.g_bits[l];
    const double* pz = t.pair[bz & kLayerMask];
    const double* pg = t.pair[bg & kLayerMask];
    const double xz = SignedUnit(bz) * pz[0];
    const double xg = SignedUnit(bg) * pg[0];
    const double tc = k.c * xg;
    const double w = 1.0 + tc;
    const double v = w * w * w;
    const double u = Unit52Open0(pending.u_bits[l]);
    const double t2 = tc * tc;
    const double squeeze = 1.0 - k.d * (t2 * t2) * ((0.75 - 0.6 * tc) + t2);
    // & rather than &&: no branch to mispredict (about 4 % of the lanes fail).
    const bool ok = (std::abs(xz) < pz[1]) & (std::abs(xg) < pg[1]) & (w >= 0.5) & (u < squeeze);
    const double re = ClampedSqrt(es) + k.half_sigma * xz;
    res[l] = re * re + k.d_sigma2 * v;
    done |= static_cast<uint32_t>(ok) << l;
  }
  return done;
#endif
}

void AddPortable(const BlockConstants& k, std::span<const double> in, RandomStream& rng,
                 std::span<double> out) {
  const ZigguratTables& t = Tables();
  PortableLanes lanes{LaneSeeds(rng)};
  const size_t n = in.size();
  bool bad = false;
  PendingBlock pending;
  for (size_t i = 0; i < n; i += 4) {
    const size_t m = std::min<size_t>(4, n - i);
    double signal[4] = {0, 0, 0, 0}, res[4];
    std::copy_n(in.data() + i, m, signal);
    pending.first = i;
    pending.done = PortableBlock(k, t, lanes, signal, res, pending, bad) | (0xFu << m & 0xFu);
    std::copy_n(res, m, out.data() + i);
    if (pending.done != 0xFu) CompleteLanes(&pending, 1, k, rng, out.data());
  }
  DRNSIM_DEMAND(!bad);  // noiseless energies are ≥ 0
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define DRNSIM_NOISE_AVX2 1

// The AVX2 kernel. Only AVX2 (no FMA): every operation is the portable kernel's, rounded the
// same way.
struct Avx2Lanes {
  __m256i s0, s1, s2, s3;
};

[[gnu::target("avx2"), gnu::always_inline]] inline __m256i Rotl4(__m256i x, int k) {
  return _mm256_or_si256(_mm256_slli_epi64(x, k), _mm256_srli_epi64(x, 64 - k));
}

[[gnu::target("avx2"), gnu::always_inline]] inline __m256i Next4(Avx2Lanes& r) {
  const __m256i result = _mm256_add_epi64(Rotl4(_mm256_add_epi64(r.s0, r.s3), 23), r.s0);
  const __m256i t = _mm256_slli_epi64(r.s1, 17);
  r.s2 = _mm256_xor_si256(r.s2, r.s0);
  r.s3 = _mm256_xor_si256(r.s3, r.s1);
  r.s1 = _mm256_xor_si256(r.s1, r.s2);
  r.s0 = _mm256_xor_si256(r.s0, r.s3);
  r.s2 = _mm256_xor_si256(r.s2, t);
  r.s3 = Rotl4(r.s3, 45);
  return result;
}

// SignedUnit of each lane.
[[gnu::target("avx2"), gnu::always_inline]] inline __m256d SignedUnit4(__m256i b) {
  const __m256i fraction = _mm256_and_si256(
      _mm256_srli_epi64(b, 11), _mm256_set1_epi64x(static_cast<int64_t>(kFractionMask)));
  const __m256d one_plus = _mm256_castsi256_pd(
      _mm256_or_si256(fraction, _mm256_set1_epi64x(static_cast<int64_t>(kOneBits))));
  // 1.0 where bit 63 is set, else 2.0 (blendv selects by the sign bit).
  const __m256d sub =
      _mm256_blendv_pd(_mm256_set1_pd(2.0), _mm256_set1_pd(1.0), _mm256_castsi256_pd(b));
  return _mm256_sub_pd(one_plus, sub);
}

// {x_i, x_{i+1}} of the four lanes' layers: one 16-byte load each, then a transpose.
[[gnu::target("avx2"), gnu::always_inline]] inline void LayerPairs4(const ZigguratTables& t,
                                                                    __m256i b, __m256d& xi,
                                                                    __m256d& xn) {
  const __m256i offset = _mm256_and_si256(
      _mm256_slli_epi64(b, 4), _mm256_set1_epi64x(static_cast<int64_t>(kLayerMask << 4)));
  const __m128i lo = _mm256_castsi256_si128(offset), hi = _mm256_extracti128_si256(offset, 1);
  const char* base = reinterpret_cast<const char*>(t.pair);
  auto at = [base](long long off) { return reinterpret_cast<const double*>(base + off); };
  const __m128d p0 = _mm_load_pd(at(_mm_cvtsi128_si64(lo)));
  const __m128d p1 = _mm_load_pd(at(_mm_extract_epi64(lo, 1)));
  const __m128d p2 = _mm_load_pd(at(_mm_cvtsi128_si64(hi)));
  const __m128d p3 = _mm_load_pd(at(_mm_extract_epi64(hi, 1)));
  const __m256d a = _mm256_insertf128_pd(_mm256_castpd128_pd256(p0), p2, 1);  // x0 n0 x2 n2
  const __m256d c = _mm256_insertf128_pd(_mm256_castpd128_pd256(p1), p3, 1);  // x1 n1 x3 n3
  xi = _mm256_unpacklo_pd(a, c);
  xn = _mm256_unpackhi_pd(a, c);
}

// One block: res = the fast-path values, `pending` = bits and signal; returns the done mask.
[[gnu::target("avx2"), gnu::always_inline]] inline uint32_t Avx2Block(
    const BlockConstants& k, const ZigguratTables& t, Avx2Lanes& lanes, __m256d es, double* res,
    PendingBlock& pending, __m256d& bad) {
  const __m256i bz = Next4(lanes), bg = Next4(lanes), bu = Next4(lanes);
  __m256d xzi, xzn, xgi, xgn;
  LayerPairs4(t, bz, xzi, xzn);
  LayerPairs4(t, bg, xgi, xgn);
  const __m256d abs_mask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7FFFFFFFFFFFFFFFLL));
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256d xz = _mm256_mul_pd(SignedUnit4(bz), xzi);
  const __m256d xg = _mm256_mul_pd(SignedUnit4(bg), xgi);
  const __m256d tc = _mm256_mul_pd(_mm256_set1_pd(k.c), xg);
  const __m256d w = _mm256_add_pd(one, tc);
  const __m256d v = _mm256_mul_pd(_mm256_mul_pd(w, w), w);
  const __m256d u = _mm256_sub_pd(
      _mm256_set1_pd(2.0),
      _mm256_castsi256_pd(_mm256_or_si256(_mm256_srli_epi64(bu, 12),
                                          _mm256_set1_epi64x(static_cast<int64_t>(kOneBits)))));
  const __m256d t2 = _mm256_mul_pd(tc, tc);
  const __m256d poly = _mm256_add_pd(
      _mm256_sub_pd(_mm256_set1_pd(0.75), _mm256_mul_pd(_mm256_set1_pd(0.6), tc)), t2);
  const __m256d squeeze = _mm256_sub_pd(
      one, _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(k.d), _mm256_mul_pd(t2, t2)), poly));
  const __m256d ok =
      _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(_mm256_and_pd(xz, abs_mask), xzn, _CMP_LT_OQ),
                                  _mm256_cmp_pd(_mm256_and_pd(xg, abs_mask), xgn, _CMP_LT_OQ)),
                    _mm256_and_pd(_mm256_cmp_pd(w, _mm256_set1_pd(0.5), _CMP_GE_OQ),
                                  _mm256_cmp_pd(u, squeeze, _CMP_LT_OQ)));
  bad = _mm256_or_pd(bad, _mm256_cmp_pd(es, _mm256_setzero_pd(), _CMP_NGE_UQ));
  const __m256d amp = _mm256_sqrt_pd(_mm256_max_pd(es, _mm256_setzero_pd()));  // ClampedSqrt
  const __m256d re = _mm256_add_pd(amp, _mm256_mul_pd(_mm256_set1_pd(k.half_sigma), xz));
  _mm256_storeu_pd(
      res, _mm256_add_pd(_mm256_mul_pd(re, re), _mm256_mul_pd(_mm256_set1_pd(k.d_sigma2), v)));
  _mm256_store_si256(reinterpret_cast<__m256i*>(pending.z_bits), bz);
  _mm256_store_si256(reinterpret_cast<__m256i*>(pending.g_bits), bg);
  _mm256_store_si256(reinterpret_cast<__m256i*>(pending.u_bits), bu);
  _mm256_storeu_pd(pending.signal_j, es);
  return static_cast<uint32_t>(_mm256_movemask_pd(ok));
}

[[gnu::target("avx2")]] void AddAvx2(const BlockConstants& k, std::span<const double> in,
                                     RandomStream& rng, std::span<double> out) {
  const ZigguratTables& t = Tables();
  const LaneSeeds seeds(rng);
  Avx2Lanes lanes{_mm256_load_si256(reinterpret_cast<const __m256i*>(seeds.s[0])),
                  _mm256_load_si256(reinterpret_cast<const __m256i*>(seeds.s[1])),
                  _mm256_load_si256(reinterpret_cast<const __m256i*>(seeds.s[2])),
                  _mm256_load_si256(reinterpret_cast<const __m256i*>(seeds.s[3]))};
  const size_t n = in.size();
  __m256d bad = _mm256_setzero_pd();
  // Lanes off the fast path are recorded without a branch (the slot is always written, and
  // kept when the block has such a lane) and completed in batches: a branch taken for one
  // block in six would cost more in mispredictions than the completions themselves.
  PendingBlock pending[kMaxPending];
  int n_pending = 0;
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    PendingBlock& p = pending[n_pending];
    const uint32_t done =
        Avx2Block(k, t, lanes, _mm256_loadu_pd(in.data() + i), out.data() + i, p, bad);
    p.first = i;
    p.done = done;
    n_pending += done != 0xFu ? 1 : 0;
    if (n_pending == kMaxPending) [[unlikely]] {
      CompleteLanes(pending, n_pending, k, rng, out.data());
      n_pending = 0;
    }
  }
  if (i < n) {  // the last partial block, padded with zeros
    const size_t m = n - i;
    double signal[4] = {0, 0, 0, 0}, res[4];
    std::copy_n(in.data() + i, m, signal);
    PendingBlock& p = pending[n_pending];
    p.done = Avx2Block(k, t, lanes, _mm256_loadu_pd(signal), res, p, bad) | (0xFu << m & 0xFu);
    p.first = i;
    std::copy_n(res, m, out.data() + i);
    n_pending += p.done != 0xFu ? 1 : 0;
  }
  if (n_pending > 0) CompleteLanes(pending, n_pending, k, rng, out.data());
  DRNSIM_DEMAND(_mm256_movemask_pd(bad) == 0);  // noiseless energies are ≥ 0
}

bool CpuHasAvx2() {
  static const bool has = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return has;
}
#endif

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
  return GammaInline(d, 1.0 / std::sqrt(9.0 * d), Tables(), rng);
}

double DrawNoisyBinJ(double signal_j, double sigma2_j, int pulses, RandomStream& rng) {
  return ScalarDraw(sigma2_j, pulses)(signal_j, Tables(), rng);
}

bool NoiseKernelAvailable(NoiseKernel kernel) {
  if (kernel != NoiseKernel::kAvx2) return true;
#ifdef DRNSIM_NOISE_AVX2
  return CpuHasAvx2();
#else
  return false;
#endif
}

RadarNoise::RadarNoise(const scene::RadarParams& p)
    : sigma2_(NoiseEnergyPerPulseJ(p)), half_sigma_(std::sqrt(0.5 * sigma2_)), pulses_(p.pulses) {
  DRNSIM_DEMAND(pulses_ >= 1 && sigma2_ >= 0);
  d_ = (pulses_ - 0.5) - 1.0 / 3.0;
  c_ = 1.0 / std::sqrt(9.0 * d_);
  d_sigma2_ = d_ * sigma2_;
}

void RadarNoise::Add(std::span<const double> noiseless_j, RandomStream& rng,
                     std::span<double> noisy_j, NoiseKernel kernel) const {
  DRNSIM_DEMAND(pulses_ >= 1);  // constructed from RadarParams
  DRNSIM_DEMAND(noiseless_j.size() == noisy_j.size());
  DRNSIM_DEMAND(NoiseKernelAvailable(kernel));
  if (noiseless_j.empty()) return;
  if (pulses_ == 1 || kernel == NoiseKernel::kScalar) {
    // One bin at a time (for N_p = 1, Γ(½) is below Marsaglia–Tsang's range: Γ(½) = Z'²/2).
    for (double e : noiseless_j) DRNSIM_DEMAND(e >= 0.0);
    const ZigguratTables& t = Tables();
    const ScalarDraw draw(sigma2_, pulses_);
    RandomStream local = rng;  // a copy whose address is never taken: state in registers
    for (size_t i = 0; i < noiseless_j.size(); ++i) noisy_j[i] = draw(noiseless_j[i], t, local);
    rng = local;
    return;
  }
  const BlockConstants k{sigma2_, half_sigma_, d_, c_, d_sigma2_};
#ifdef DRNSIM_NOISE_AVX2
  if (kernel == NoiseKernel::kAvx2 || (kernel == NoiseKernel::kAuto && CpuHasAvx2())) {
    AddAvx2(k, noiseless_j, rng, noisy_j);
    return;
  }
#endif
  AddPortable(k, noiseless_j, rng, noisy_j);
}

void AddRadarNoise(const scene::RadarParams& p, std::span<const double> noiseless_j,
                   RandomStream& rng, std::span<double> noisy_j) {
  RadarNoise(p).Add(noiseless_j, rng, noisy_j);
}

void AddRadarNoise(const scene::RadarParams& p, std::span<const double> noiseless_j,
                   RandomStream& rng, std::span<double> noisy_j, NoiseKernel kernel) {
  RadarNoise(p).Add(noiseless_j, rng, noisy_j, kernel);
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
