#include "sample/vertex_batch.h"

#include <immintrin.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <numbers>

#include "sample/local_energy.h"
#include "sample/metropolis.h"
#include "sample/vertex_sweep.h"

// Only the functions marked MRFMESH_TARGET use AVX-512 or AVX2, and they run only after the
// CPU check of simd_width(): the rest of this file (and every inline function it
// instantiates, Eigen's included) is compiled for the portable default target. This file is
// compiled with -ffp-contract=off (CMakeLists.txt): a fused multiply-add would round
// differently from the scalar code.
// GCC 12's AVX-512 headers start unmasked intrinsics from _mm512_undefined_*() and then warn
// that it is uninitialised (a false positive, fixed in later GCC).
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace mrfmesh::sample {
namespace {

// What the kernel reads: raw views of the sampler's state.
struct Model {
  const int* ring;  // RingFace {f, a, b} triples
  const int* ring_begin;
  const int* stencil;  // StencilEdge {e, slot, other} triples
  const int* stencil_begin;
  const int* inner_end;
  const double* V;
  const double* V0;
  const double* face_normal;
  const double* face_area2;
  const double* eps;
  const double* potential;
  bool unit_weights;  // every eps_e is 1: eps_e * x == x, the weights need not be read
  double alpha, sigma_n, sigma_t;
};

struct Buffers {
  double *ax, *ay, *az, *bx, *by, *bz, *nx, *ny, *nz, *area, *inner, *outer;
};

// ---- AVX-512: eight lanes, masks in mask registers.
namespace avx512 {

#define MRFMESH_TARGET __attribute__((target("avx512f,avx512dq,avx512vl,avx512bw")))
constexpr int W = 8;
using D = __m512d;   // one double per lane; GCC's vector extension gives + - * / lane-wise
using I = __m256i;   // one int per lane
using M = __mmask8;  // one bit per lane

MRFMESH_TARGET inline D splat(double x) { return _mm512_set1_pd(x); }
MRFMESH_TARGET inline D zero() { return _mm512_setzero_pd(); }
MRFMESH_TARGET inline I splat_i(int x) { return _mm256_set1_epi32(x); }
MRFMESH_TARGET inline D select(M m, D a, D b) { return _mm512_mask_blend_pd(m, b, a); }  // m ? a : b
MRFMESH_TARGET inline M greater(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
MRFMESH_TARGET inline M less(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
MRFMESH_TARGET inline M less_equal(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_LE_OQ); }
MRFMESH_TARGET inline M greater_i(I a, int b) { return _mm256_cmpgt_epi32_mask(a, splat_i(b)); }
MRFMESH_TARGET inline D abs(D x) { return _mm512_abs_pd(x); }
MRFMESH_TARGET inline D sqrt(D x) { return _mm512_sqrt_pd(x); }
MRFMESH_TARGET inline M equal_i(I a, int b) { return _mm256_cmpeq_epi32_mask(a, splat_i(b)); }
MRFMESH_TARGET inline M both(M a, M b) { return a & b; }
MRFMESH_TARGET inline M live_mask(int count) { return static_cast<M>((1u << count) - 1); }
MRFMESH_TARGET inline I add(I a, I b) { return _mm256_add_epi32(a, b); }
MRFMESH_TARGET inline I sub_i(I a, I b) { return _mm256_sub_epi32(a, b); }
MRFMESH_TARGET inline I times3(I a) { return _mm256_add_epi32(a, _mm256_add_epi32(a, a)); }
MRFMESH_TARGET inline I load_i(const int* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
MRFMESH_TARGET inline D load(const double* p) { return _mm512_loadu_pd(p); }
MRFMESH_TARGET inline void store(double* p, D x) { _mm512_storeu_pd(p, x); }
MRFMESH_TARGET inline I load_lanes(const int* p) { return load_i(p); }
MRFMESH_TARGET inline void to_ints(I a, int* out) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), a); }
MRFMESH_TARGET inline D mask_add(D a, M m, D x) { return _mm512_mask_add_pd(a, m, a, x); }  // m ? a + x : a
MRFMESH_TARGET inline D masked_load(D a, M m, const double* p) { return _mm512_mask_loadu_pd(a, m, p); }

// base[index] in the lanes of m, 0 elsewhere (masked lanes never touch memory).
MRFMESH_TARGET inline D gather(M m, I index, const double* base) {
  return _mm512_mask_i32gather_pd(zero(), m, index, base, 8);
}
MRFMESH_TARGET inline I gather_i(M m, I index, const int* base) {
  return _mm256_mmask_i32gather_epi32(_mm256_setzero_si256(), m, index, base, 4);
}
// The ints base[index] and base[index + 1] in the lanes of m with one 64-bit gather.
MRFMESH_TARGET inline void gather_pair(M m, I index, const int* base, I& first, I& second) {
  const __m512i q = _mm512_mask_i32gather_epi64(_mm512_setzero_si512(), m, index, base, 4);
  first = _mm512_cvtepi64_epi32(q);  // little-endian: base[index] in the low half
  second = _mm512_cvtepi64_epi32(_mm512_srli_epi64(q, 32));
}

#include "sample/vertex_batch_lanes.inc"

// The high 64 bits of a * b for 64-bit a (lanes) and b, from four 32 x 32 -> 64 products.
MRFMESH_TARGET inline __m512i mulhi64(__m512i a, std::uint64_t b) {
  const __m512i low32 = _mm512_set1_epi64(0xffffffffLL);
  const __m512i bl = _mm512_set1_epi64(static_cast<long long>(b & 0xffffffffULL));
  const __m512i bh = _mm512_set1_epi64(static_cast<long long>(b >> 32));
  const __m512i ah = _mm512_srli_epi64(a, 32);
  const __m512i ll = _mm512_mul_epu32(a, bl), lh = _mm512_mul_epu32(a, bh);
  const __m512i hl = _mm512_mul_epu32(ah, bl), hh = _mm512_mul_epu32(ah, bh);
  const __m512i mid = _mm512_add_epi64(_mm512_add_epi64(_mm512_srli_epi64(ll, 32), _mm512_and_si512(lh, low32)),
                                       _mm512_and_si512(hl, low32));  // < 3 * 2^32: no overflow
  return _mm512_add_epi64(_mm512_add_epi64(hh, _mm512_srli_epi64(lh, 32)),
                          _mm512_add_epi64(_mm512_srli_epi64(hl, 32), _mm512_srli_epi64(mid, 32)));
}

// RandomStream::proposal_bits for eight sites: Random123's Philox4x64-10 (philox.h: ten
// rounds of two 64 x 64 -> 128 multiplications, the key bumped by the Weyl constants between
// rounds) on the counters {site, sweep, 0, 0}. Integer arithmetic, so the same bits exactly.
MRFMESH_TARGET void philox(const r123::Philox4x64::key_type& key, std::uint64_t sweep, const int* sites,
                           std::uint64_t (*bits)[W]) {
  constexpr std::uint64_t kM0 = 0xD2E7470EE14C6C93ULL, kM1 = 0xCA5A826395121157ULL;
  constexpr std::uint64_t kW0 = 0x9E3779B97F4A7C15ULL, kW1 = 0xBB67AE8584CAA73BULL;
  __m512i c0 = _mm512_cvtepi32_epi64(load_i(sites));  // sites are >= 0
  __m512i c1 = _mm512_set1_epi64(static_cast<long long>(sweep)), c2 = _mm512_setzero_si512(),
          c3 = _mm512_setzero_si512();
  std::uint64_t k0 = key[0], k1 = key[1];
  for (int round = 0; round < 10; ++round) {
    if (round > 0) k0 += kW0, k1 += kW1;
    const __m512i hi0 = mulhi64(c0, kM0), lo0 = _mm512_mullo_epi64(c0, _mm512_set1_epi64(static_cast<long long>(kM0)));
    const __m512i hi1 = mulhi64(c2, kM1), lo1 = _mm512_mullo_epi64(c2, _mm512_set1_epi64(static_cast<long long>(kM1)));
    const __m512i n0 = _mm512_xor_si512(_mm512_xor_si512(hi1, c1), _mm512_set1_epi64(static_cast<long long>(k0)));
    const __m512i n2 = _mm512_xor_si512(_mm512_xor_si512(hi0, c3), _mm512_set1_epi64(static_cast<long long>(k1)));
    c0 = n0, c1 = lo1, c2 = n2, c3 = lo0;
  }
  _mm512_storeu_si512(bits[0], c0);
  _mm512_storeu_si512(bits[1], c1);
  _mm512_storeu_si512(bits[2], c2);
}

// fast::log (fast_math.h), lane by lane.
MRFMESH_TARGET inline D fast_log(D x) {
  const __m512i one = _mm512_set1_epi64(0x3ff0000000000000LL), sqrt_half = _mm512_set1_epi64(0x3fe6a09e667f3bcdLL);
  const __m512i ix = _mm512_add_epi64(_mm512_castpd_si512(x), _mm512_sub_epi64(one, sqrt_half));
  const __m512i e = _mm512_sub_epi64(_mm512_srli_epi64(ix, 52), _mm512_set1_epi64(0x3ff));
  const D m =
      _mm512_castsi512_pd(_mm512_add_epi64(_mm512_and_si512(ix, _mm512_set1_epi64(0x000fffffffffffffLL)), sqrt_half));
  const D s = (m - splat(1.0)) / (m + splat(1.0));
  const D s2 = s * s;
  const D series =
      splat(1.0) + s2 * (splat(1.0 / 3) + s2 * (splat(1.0 / 5) + s2 * (splat(1.0 / 7) + s2 * splat(1.0 / 9))));
  return splat(2.0) * s * series + _mm512_cvtepi64_pd(e) * splat(std::numbers::ln2);
}

// fast::sincos_2pi (fast_math.h), lane by lane.
MRFMESH_TARGET inline void sincos_2pi(D u, D& c, D& s) {
  const D x = splat(4.0) * u;
  const I k = _mm512_cvttpd_epi32(x + splat(0.5));  // static_cast<int>: truncation
  const D b = (x - _mm512_cvtepi32_pd(k)) * splat(std::numbers::pi / 2);
  const D b2 = b * b;
  const D sb = b * (splat(1.0) + b2 * (splat(-1.0 / 6) +
                                       b2 * (splat(1.0 / 120) + b2 * (splat(-1.0 / 5040) + b2 * splat(1.0 / 362880)))));
  const D cb = splat(1.0) +
               b2 * (splat(-0.5) +
                     b2 * (splat(1.0 / 24) +
                           b2 * (splat(-1.0 / 720) + b2 * (splat(1.0 / 40320) + b2 * splat(-1.0 / 3628800)))));
  const M odd = _mm256_test_epi32_mask(k, splat_i(1));
  const D sign = select(_mm256_test_epi32_mask(k, splat_i(2)), splat(-1.0), splat(1.0));
  c = sign * select(odd, -sb, cb);
  s = sign * select(odd, cb, sb);
}

// The three normals of RandomStream::proposal_numbers (Box-Muller on the 32-bit halves of
// Philox lanes 0 and 1) for eight sites: bits[i][l] is lane i of site l's Philox output.
MRFMESH_TARGET void box_muller(const std::uint64_t (*bits)[W], double (*z)[W]) {
  D r[2], c[2], s[2];
  for (int i = 0; i < 2; ++i) {
    const __m512i x = _mm512_loadu_si512(bits[i]);
    const D u1 = (_mm512_cvtepu64_pd(_mm512_srli_epi64(x, 32)) + splat(0.5)) * splat(0x1p-32);
    const D u2 = _mm512_cvtepu64_pd(_mm512_and_si512(x, _mm512_set1_epi64(0xffffffffLL))) * splat(0x1p-32);
    r[i] = sqrt(splat(-2.0) * fast_log(u1));
    sincos_2pi(u2, c[i], s[i]);
  }
  store(z[0], r[0] * c[0]), store(z[1], r[0] * s[0]), store(z[2], r[1] * c[1]);  // z[3] is not used
}

#undef MRFMESH_TARGET
}  // namespace avx512

// ---- AVX2: four lanes; ints and masks in 64-bit lanes like the doubles, so one mask serves both.
namespace avx2 {

#define MRFMESH_TARGET __attribute__((target("avx2")))
constexpr int W = 4;
using D = __m256d;  // one double per lane
using I = __m256i;  // one int per lane, as int64
using M = __m256d;  // all ones in the lanes that take part

MRFMESH_TARGET inline D splat(double x) { return _mm256_set1_pd(x); }
MRFMESH_TARGET inline D zero() { return _mm256_setzero_pd(); }
MRFMESH_TARGET inline I splat_i(int x) { return _mm256_set1_epi64x(x); }
MRFMESH_TARGET inline D select(M m, D a, D b) { return _mm256_blendv_pd(b, a, m); }  // m ? a : b
MRFMESH_TARGET inline M greater(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
MRFMESH_TARGET inline M less(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
MRFMESH_TARGET inline M less_equal(D a, D b) { return _mm256_cmp_pd(a, b, _CMP_LE_OQ); }
MRFMESH_TARGET inline M greater_i(I a, int b) { return _mm256_castsi256_pd(_mm256_cmpgt_epi64(a, splat_i(b))); }
MRFMESH_TARGET inline M equal_i(I a, int b) { return _mm256_castsi256_pd(_mm256_cmpeq_epi64(a, splat_i(b))); }
MRFMESH_TARGET inline M both(M a, M b) { return _mm256_and_pd(a, b); }
MRFMESH_TARGET inline M live_mask(int count) {
  return _mm256_castsi256_pd(_mm256_cmpgt_epi64(splat_i(count), _mm256_setr_epi64x(0, 1, 2, 3)));
}
MRFMESH_TARGET inline D abs(D x) { return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x); }
MRFMESH_TARGET inline D sqrt(D x) { return _mm256_sqrt_pd(x); }
MRFMESH_TARGET inline I add(I a, I b) { return _mm256_add_epi64(a, b); }
MRFMESH_TARGET inline I sub_i(I a, I b) { return _mm256_sub_epi64(a, b); }
MRFMESH_TARGET inline I times3(I a) { return _mm256_add_epi64(a, _mm256_add_epi64(a, a)); }
MRFMESH_TARGET inline D load(const double* p) { return _mm256_loadu_pd(p); }
MRFMESH_TARGET inline void store(double* p, D x) { _mm256_storeu_pd(p, x); }
MRFMESH_TARGET inline I load_lanes(const int* p) {
  return _mm256_cvtepi32_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
}
MRFMESH_TARGET inline void to_ints(I a, int* out) {
  alignas(32) long long t[W];
  _mm256_store_si256(reinterpret_cast<__m256i*>(t), a);
  for (int l = 0; l < W; ++l) out[l] = static_cast<int>(t[l]);
}
MRFMESH_TARGET inline D mask_add(D a, M m, D x) { return select(m, a + x, a); }
MRFMESH_TARGET inline D masked_load(D a, M m, const double* p) { return select(m, load(p), a); }  // p: a whole vector

// base[index] in the lanes of m, 0 elsewhere (masked lanes never touch memory).
MRFMESH_TARGET inline D gather(M m, I index, const double* base) {
  return _mm256_mask_i64gather_pd(zero(), base, index, m, 8);
}
MRFMESH_TARGET inline I gather_i(M m, I index, const int* base) {
  const __m128i m32 = _mm256_castsi256_si128(
      _mm256_permutevar8x32_epi32(_mm256_castpd_si256(m), _mm256_setr_epi32(0, 2, 4, 6, 0, 0, 0, 0)));
  return _mm256_cvtepi32_epi64(_mm256_mask_i64gather_epi32(_mm_setzero_si128(), base, index, m32, 4));
}
// The ints base[index] and base[index + 1] (both >= 0) in the lanes of m with one 64-bit gather.
MRFMESH_TARGET inline void gather_pair(M m, I index, const int* base, I& first, I& second) {
  const I q = _mm256_mask_i64gather_epi64(_mm256_setzero_si256(), reinterpret_cast<const long long*>(base), index,
                                          _mm256_castpd_si256(m), 4);
  first = _mm256_and_si256(q, _mm256_set1_epi64x(0xffffffffLL));  // little-endian: base[index] low
  second = _mm256_srli_epi64(q, 32);
}

#include "sample/vertex_batch_lanes.inc"

#undef MRFMESH_TARGET
}  // namespace avx2

}  // namespace

VertexBatch::VertexBatch(const LocalEnergy& energy)
    : width_(simd_width()), max_faces_(energy.max_faces_), max_stencil_(energy.max_stencil_) {
  for (auto* a : {&ax_, &ay_, &az_, &bx_, &by_, &bz_, &nx_, &ny_, &nz_, &area_})
    a->resize(std::size_t(max_faces_) * kLanes);
  for (auto* a : {&inner_, &outer_}) a->resize(std::size_t(max_stencil_) * kLanes);
}

int VertexBatch::simd_width() {
  static const int cpu = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                                 __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw")
                             ? 8
                         : __builtin_cpu_supports("avx2") ? 4
                                                          : 0;
  if (std::getenv("MRFMESH_NO_SIMD")) return 0;
  const char* forced = std::getenv("MRFMESH_SIMD");  // "avx2": the four-lane path on an AVX-512 CPU (tests)
  return forced && std::strcmp(forced, "avx2") == 0 && cpu >= 4 ? 4 : cpu;
}

bool VertexBatch::applies(Proposal proposal, Prior prior) {
  return proposal == Proposal::Normal && (prior == Prior::Quadratic || prior == Prior::Sqrt) && simd_width() > 0;
}

// Asks for the cache lines that the batch lanes of v will read (LocalEnergy's caches at v's
// ring and stencil). Gathers do not train the hardware prefetchers the way the scalar loads
// did: without this, meshes beyond the L2 cache (100k vertices) ran no faster than scalar.
void VertexBatch::prefetch(const LocalEnergy& e, const Positions& V, int v) {
  for (const RingFace& r : e.ring(v)) {
    __builtin_prefetch(&V(r.a, 0));
    __builtin_prefetch(&V(r.b, 0));
    __builtin_prefetch(&e.face_normal(r.f));
    __builtin_prefetch(&e.face_area2_[r.f]);
  }
  const int inner_end = e.inner_end_[v], last = e.stencil_begin_[v + 1];
  for (int j = e.stencil_begin_[v]; j < last; ++j) {
    __builtin_prefetch(&e.edge_potential_[e.stencil_[j].e]);
    if (j >= inner_end) __builtin_prefetch(&e.face_normal(e.stencil_[j].other));
  }
  __builtin_prefetch(&e.V0_(v, 0));
}

int VertexBatch::moves(VertexSampler& sampler, std::span<const int> members, std::uint64_t sweep, double T) {
  // Movable members in batches of width_ lanes; while one batch runs, the next one's data is
  // on its way (prefetch).
  std::size_t i = 0;
  const auto fill = [&](int* lanes) {
    int count = 0;
    while (count < width_ && i < members.size())
      if (const int v = members[i++]; sampler.movable[v]) lanes[count++] = v;
    return count;
  };
  int accepted = 0, next[kLanes];
  for (int count = fill(lanes_); count > 0;) {
    const int next_count = fill(next);
    for (int l = 0; l < next_count; ++l) prefetch(sampler.energy, sampler.V, next[l]);
    accepted += run(sampler, count, sweep, T);
    std::copy(next, next + next_count, lanes_);
    count = next_count;
  }
  return accepted;
}

int VertexBatch::run(VertexSampler& sampler, int count, std::uint64_t sweep, double T) {
  LocalEnergy& e = sampler.energy;
  const int W = width_;
  for (int l = count; l < W; ++l) lanes_[l] = lanes_[0];  // idle lanes: a valid index, masked anyway
  // RandomStream::proposal_numbers() for the lanes.
  if (W == 8) {
    avx512::philox(sampler.proposal_rng.key(), sweep, lanes_, bits_);
    avx512::box_muller(bits_, z_);
    for (int l = 0; l < count; ++l) u_[l] = RandomStream::acceptance_uniform(bits_[2][l]);
  } else {
    for (int l = 0; l < count; ++l) {
      const ProposalNumbers r = sampler.proposal_rng.proposal_numbers(sweep, static_cast<std::uint64_t>(lanes_[l]));
      for (int c = 0; c < 3; ++c) z_[c][l] = r.z[c];
      u_[l] = r.u;
    }
  }
  const Model model{reinterpret_cast<const int*>(e.ring_.data()),
                    e.topo_.vertex_faces.offsets.data(),
                    reinterpret_cast<const int*>(e.stencil_.data()),
                    e.stencil_begin_.data(),
                    e.inner_end_.data(),
                    sampler.V.data(),
                    e.V0_.data(),
                    e.face_normal_.data()->data(),
                    e.face_area2_.data(),
                    e.eps_.data(),
                    e.edge_potential_.data(),
                    e.unit_weights_,
                    e.alpha_,
                    sampler.proposal.sigma_n,
                    sampler.proposal.sigma_t};
  // Lane l of slot i at [i * W + l].
  const Buffers b{ax_.data(), ay_.data(), az_.data(), bx_.data(), by_.data(), bz_.data(),
                  nx_.data(), ny_.data(), nz_.data(), area_.data(), inner_.data(), outer_.data()};
  const double* z[3] = {z_[0], z_[1], z_[2]};
  double* p[3] = {p_[0], p_[1], p_[2]};
  const bool quadratic = e.prior_.prior == Prior::Quadratic;
  if (W == 8) {
    if (quadratic) avx512::propose_and_delta<Prior::Quadratic>(model, lanes_, count, z, b, p, delta_);
    else avx512::propose_and_delta<Prior::Sqrt>(model, lanes_, count, z, b, p, delta_);
  } else {
    if (quadratic) avx2::propose_and_delta<Prior::Quadratic>(model, lanes_, count, z, b, p, delta_);
    else avx2::propose_and_delta<Prior::Sqrt>(model, lanes_, count, z, b, p, delta_);
  }

  // Metropolis test and commit (LocalEnergy::store_move) lane by lane, from the batch's buffers.
  int accepted = 0;
  for (int l = 0; l < count; ++l) {
    if (!metropolis_accept(delta_[l], T, u_[l])) continue;
    ++accepted;
    const int v = lanes_[l];
    const int inner = e.inner_end_[v] - e.stencil_begin_[v];
    e.store_move(
        v, Vec3(p_[0][l], p_[1][l], p_[2][l]), sampler.V,
        [&](std::size_t i) {
          const std::size_t k = i * W + l;
          return std::pair{Vec3(nx_[k], ny_[k], nz_[k]), area_[k]};
        },
        [&](int k) { return k < inner ? inner_[k * W + l] : outer_[(k - inner) * W + l]; });
  }
  return accepted;
}

}  // namespace mrfmesh::sample
