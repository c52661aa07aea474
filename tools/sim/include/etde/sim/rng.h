// A small, fast, portable pseudo-random generator for the simulator's noise: xoshiro256+ seeded
// through splitmix64 from (seed, stream). Hand-rolled rather than <random>'s distributions so a
// given seed gives bit-identical frames with every standard library and compiler.
#pragma once

#include <cmath>
#include <cstdint>

namespace etde::sim {

// splitmix64 step (Steele, Lea, Flood 2014): a good 64-bit mixer, used to expand seeds.
constexpr std::uint64_t SplitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

class Rng {
 public:
  // Independent streams for (seed, stream): e.g. stream = frame index, so frame k's noise does
  // not depend on which frames were rendered before it.
  Rng(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t sm = seed ^ (0xD1B54A32D192ED03ull * (stream + 1));
    for (auto& word : s_) word = SplitMix64(sm);
  }

  std::uint64_t NextU64() {
    const std::uint64_t result = s_[0] + s_[3];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = (s_[3] << 45) | (s_[3] >> 19);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

  // Standard normal by the ziggurat method (Marsaglia & Tsang 2000, 128 layers): one 64-bit
  // draw and a table look-up for ~99 % of values. The layer index and the value use different
  // bits of the draw (Doornik 2005's correction).
  double Normal();

 private:
  std::uint64_t s_[4];
};

namespace detail {

struct ZigguratTables {
  std::uint32_t k[128];
  double w[128];
  double f[128];
  ZigguratTables() {
    constexpr double kM = 2147483648.0;  // 2^31
    double dn = 3.442619855899;          // start of the tail, 128 layers
    double tn = dn;
    constexpr double kV = 9.91256303526217e-3;  // area of each layer
    const double q = kV / std::exp(-0.5 * dn * dn);
    k[0] = static_cast<std::uint32_t>((dn / q) * kM);
    k[1] = 0;
    w[0] = q / kM;
    w[127] = dn / kM;
    f[0] = 1.0;
    f[127] = std::exp(-0.5 * dn * dn);
    for (int i = 126; i >= 1; --i) {
      dn = std::sqrt(-2.0 * std::log(kV / dn + std::exp(-0.5 * dn * dn)));
      k[i + 1] = static_cast<std::uint32_t>((dn / tn) * kM);
      tn = dn;
      f[i] = std::exp(-0.5 * dn * dn);
      w[i] = dn / kM;
    }
  }
};

inline const ZigguratTables& Ziggurat() {
  static const ZigguratTables tables;
  return tables;
}

}  // namespace detail

inline double Rng::Normal() {
  const detail::ZigguratTables& z = detail::Ziggurat();
  constexpr double kTail = 3.442619855899;
  while (true) {
    const std::uint64_t bits = NextU64();
    const int layer = static_cast<int>(bits & 127u);
    const auto hz = static_cast<std::int32_t>(bits >> 32);
    const std::uint32_t magnitude = hz < 0
                                        ? static_cast<std::uint32_t>(-static_cast<std::int64_t>(hz))
                                        : static_cast<std::uint32_t>(hz);
    const double x = hz * z.w[layer];
    if (magnitude < z.k[layer]) return x;
    if (layer == 0) {  // the tail beyond kTail (Marsaglia 1964)
      double tx;
      double ty;
      do {
        tx = -std::log(1.0 - Uniform()) / kTail;
        ty = -std::log(1.0 - Uniform());
      } while (ty + ty < tx * tx);
      return hz > 0 ? kTail + tx : -kTail - tx;
    }
    if (z.f[layer] + Uniform() * (z.f[layer - 1] - z.f[layer]) < std::exp(-0.5 * x * x)) return x;
  }
}

}  // namespace etde::sim
