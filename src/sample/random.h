#pragma once
// Reproducible random numbers: a counter-based generator (Random123's Philox4x64-10).
// A draw is a pure function of (seed, purpose, sweep, site, block), so results do not
// depend on the order in which sites are visited or on the number of threads, and the
// same numbers can be produced on a GPU.

#include <Random123/philox.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace mrfmesh {

/// What a stream is used for; distinct purposes never share numbers.
enum class Purpose : std::uint64_t {
  Noise = 1,
  VertexProposal = 2,
  VertexAccept = 3,
  EdgeProposal = 4,
  EdgeAccept = 5,
  SweepOrder = 6,
};

class RandomStream {
 public:
  RandomStream(std::uint64_t seed, Purpose purpose) : key_{{seed, static_cast<std::uint64_t>(purpose)}} {}

  /// Four uniforms in (0, 1), 53-bit resolution, for (sweep, site, block).
  std::array<double, 4> uniforms(std::uint64_t sweep, std::uint64_t site, std::uint64_t block = 0) const {
    const r123::Philox4x64::ctr_type ctr = {{site, sweep, block, 0}};
    const auto bits = r123::Philox4x64()(ctr, key_);
    std::array<double, 4> u;
    for (int i = 0; i < 4; ++i) u[i] = (static_cast<double>(bits[i] >> 11) + 0.5) * 0x1p-53;
    return u;
  }

  /// Four independent standard normals via the Box-Muller transform (thesis App. A).
  std::array<double, 4> normals(std::uint64_t sweep, std::uint64_t site, std::uint64_t block = 0) const {
    const auto u = uniforms(sweep, site, block);
    std::array<double, 4> z;
    for (int i = 0; i < 4; i += 2) {
      const double r = std::sqrt(-2.0 * std::log(u[i]));  // u in (0,1): log finite
      const double t = 2.0 * std::numbers::pi * u[i + 1];
      z[i] = r * std::cos(t);
      z[i + 1] = r * std::sin(t);
    }
    return z;
  }

 private:
  r123::Philox4x64::key_type key_;
};

}  // namespace mrfmesh
