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

#include "sample/fast_math.h"

namespace mrfmesh {

/// Everything one vertex proposal and its acceptance test draw (thesis 6.7.1, 4.1).
struct ProposalNumbers {
  std::array<double, 4> z;  ///< standard normals (Box-Muller on 32-bit uniforms, fast log/sincos)
  double u;                 ///< uniform in (0, 1) for the Metropolis test, 53-bit resolution
};

/// What a stream is used for; distinct purposes never share numbers.
enum class Purpose : std::uint64_t {
  Noise = 1,
  VertexProposal = 2,
  VertexAccept = 3,  ///< retired: proposal_numbers() gives the acceptance uniform (kept so numbers stay put)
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

  /// The numbers of one vertex proposal from a single Philox call: lanes 0 and 1 split into
  /// four 32-bit uniforms for two Box-Muller pairs, lane 2 is the acceptance uniform. The
  /// transcendental functions are the cheap ones of fast_math.h (errors ~1e-9, irrelevant
  /// for a proposal; thesis App. A); the profile had Philox, log and sincos at ~25% of a
  /// quadratic proposal with normals() and a separate acceptance draw.
  ProposalNumbers proposal_numbers(std::uint64_t sweep, std::uint64_t site) const {
    const auto bits = proposal_bits(sweep, site);
    ProposalNumbers n;
    for (int i = 0; i < 2; ++i) {
      const double u1 = (static_cast<double>(bits[i] >> 32) + 0.5) * 0x1p-32;  // in (0, 1): log finite
      const double u2 = static_cast<double>(bits[i] & 0xffffffffULL) * 0x1p-32;
      const double r = std::sqrt(-2.0 * sample::fast::log(u1));
      double c, s;
      sample::fast::sincos_2pi(u2, c, s);
      n.z[2 * i] = r * c;
      n.z[2 * i + 1] = r * s;
    }
    n.u = acceptance_uniform(bits[2]);
    return n;
  }

  /// The Philox output behind proposal_numbers(sweep, site) (the batched sweep of
  /// vertex_batch.cpp turns lanes 0 and 1 into normals eight sites at a time).
  std::array<std::uint64_t, 4> proposal_bits(std::uint64_t sweep, std::uint64_t site) const {
    const r123::Philox4x64::ctr_type ctr = {{site, sweep, 0, 0}};
    const auto bits = r123::Philox4x64()(ctr, key_);
    return {bits[0], bits[1], bits[2], bits[3]};
  }

  /// The Philox key (seed, purpose), for vectorised copies of proposal_bits().
  const r123::Philox4x64::key_type& key() const { return key_; }

  /// ProposalNumbers::u from lane 2 of proposal_bits().
  static double acceptance_uniform(std::uint64_t bits) { return (static_cast<double>(bits >> 11) + 0.5) * 0x1p-53; }

 private:
  r123::Philox4x64::key_type key_;
};

}  // namespace mrfmesh
