#include "sample/vertex_batch.h"

#include <immintrin.h>

#include <algorithm>
#include <cstdlib>
#include <numbers>

#include "sample/local_energy.h"
#include "sample/metropolis.h"
#include "sample/vertex_sweep.h"

// Only the functions marked MRFMESH_AVX512 use AVX-512, and they run only after the CPU check
// in VertexBatch::applies: the rest of this file (and every inline function it instantiates,
// Eigen's included) is compiled for the portable default target. This file is compiled with
// -ffp-contract=off (CMakeLists.txt): a fused multiply-add would round differently from the
// scalar code.
#define MRFMESH_AVX512 __attribute__((target("avx512f,avx512dq,avx512vl,avx512bw")))
// GCC 12's AVX-512 headers start unmasked intrinsics from _mm512_undefined_*() and then warn
// that it is uninitialised (a false positive, fixed in later GCC).
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

namespace mrfmesh::sample {
namespace {

constexpr int W = VertexBatch::kLanes;
using D = __m512d;   // one double per lane; GCC's vector extension gives + - * / lane-wise
using I = __m256i;   // one int per lane
using M = __mmask8;  // one bit per lane

struct D3 {
  D x, y, z;
};

MRFMESH_AVX512 inline D splat(double x) { return _mm512_set1_pd(x); }
MRFMESH_AVX512 inline D zero() { return _mm512_setzero_pd(); }
MRFMESH_AVX512 inline I splat_i(int x) { return _mm256_set1_epi32(x); }
MRFMESH_AVX512 inline D select(M m, D a, D b) { return _mm512_mask_blend_pd(m, b, a); }  // m ? a : b
MRFMESH_AVX512 inline M greater(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
MRFMESH_AVX512 inline M less(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
MRFMESH_AVX512 inline M less_equal(D a, D b) { return _mm512_cmp_pd_mask(a, b, _CMP_LE_OQ); }
MRFMESH_AVX512 inline M greater_i(I a, int b) { return _mm256_cmpgt_epi32_mask(a, splat_i(b)); }
MRFMESH_AVX512 inline D abs(D x) { return _mm512_abs_pd(x); }
MRFMESH_AVX512 inline D sqrt(D x) { return _mm512_sqrt_pd(x); }
MRFMESH_AVX512 inline I add(I a, I b) { return _mm256_add_epi32(a, b); }
MRFMESH_AVX512 inline I times3(I a) { return _mm256_add_epi32(a, _mm256_add_epi32(a, a)); }
MRFMESH_AVX512 inline I load_i(const int* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
MRFMESH_AVX512 inline D load(const double* p) { return _mm512_loadu_pd(p); }
MRFMESH_AVX512 inline void store(double* p, D x) { _mm512_storeu_pd(p, x); }

// base[index] in the lanes of m, 0 elsewhere (masked lanes never touch memory).
MRFMESH_AVX512 inline D gather(M m, I index, const double* base) {
  return _mm512_mask_i32gather_pd(zero(), m, index, base, 8);
}
MRFMESH_AVX512 inline I gather_i(M m, I index, const int* base) {
  return _mm256_mmask_i32gather_epi32(_mm256_setzero_si256(), m, index, base, 4);
}
// The ints base[index] and base[index + 1] in the lanes of m with one 64-bit gather.
MRFMESH_AVX512 inline void gather_pair(M m, I index, const int* base, I& first, I& second) {
  const __m512i q = _mm512_mask_i32gather_epi64(_mm512_setzero_si512(), m, index, base, 4);
  first = _mm512_cvtepi64_epi32(q);  // little-endian: base[index] in the low half
  second = _mm512_cvtepi64_epi32(_mm512_srli_epi64(q, 32));
}
// Row `row` of a row-major #rows x 3 array of doubles.
MRFMESH_AVX512 inline D3 gather3(M m, I row, const double* base) {
  const I i = times3(row);
  return {gather(m, i, base), gather(m, i, base + 1), gather(m, i, base + 2)};
}
MRFMESH_AVX512 inline D3 load3(const double* x, const double* y, const double* z) { return {load(x), load(y), load(z)}; }

// Eigen's Vector3d operations as the scalar build evaluates them (SSE2 packets of two): sums
// of three terms left to right, (x + y) + z; cross products by the textbook formula.
MRFMESH_AVX512 inline D3 operator-(const D3& a, const D3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
MRFMESH_AVX512 inline D3 operator+(const D3& a, const D3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
MRFMESH_AVX512 inline D3 operator*(D s, const D3& a) { return {s * a.x, s * a.y, s * a.z}; }
MRFMESH_AVX512 inline D3 operator*(const D3& a, D s) { return {a.x * s, a.y * s, a.z * s}; }
MRFMESH_AVX512 inline D dot(const D3& a, const D3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
MRFMESH_AVX512 inline D squared_norm(const D3& a) { return (a.x * a.x + a.y * a.y) + a.z * a.z; }
MRFMESH_AVX512 inline D3 cross(const D3& a, const D3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
MRFMESH_AVX512 inline D3 select(M m, const D3& a, const D3& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
// n * (1 / len) where len > 0, else zero: the unit normal of LocalEnergy::delta_for and
// vertex_normal().
MRFMESH_AVX512 inline D3 unit_or_zero(const D3& n, D len) {
  const D inv = splat(1.0) / len;
  const M positive = greater(len, zero());
  return select(positive, n * inv, D3{zero(), zero(), zero()});
}

// fast::atan2_nonneg (fast_math.h), lane by lane.
MRFMESH_AVX512 inline D atan2_nonneg(D s, D c) {
  const D ac = abs(c);
  const M steep = greater(s, ac);
  const D hi = select(steep, s, ac), lo = select(steep, ac, s);
  const D x = select(greater(hi, zero()), lo / hi, zero());
  const D z = x * x;
  D a = x * (splat(0.9998660) +
             z * (splat(-0.3302995) + z * (splat(0.1801410) + z * (splat(-0.0851330) + z * splat(0.0208351)))));
  a = select(steep, splat(std::numbers::pi / 2) - a, a);
  return select(less(c, zero()), splat(std::numbers::pi) - a, a);
}

// The high 64 bits of a * b for 64-bit a (lanes) and b, from four 32 x 32 -> 64 products.
MRFMESH_AVX512 inline __m512i mulhi64(__m512i a, std::uint64_t b) {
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
MRFMESH_AVX512 void philox(const r123::Philox4x64::key_type& key, std::uint64_t sweep, const int* sites,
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
MRFMESH_AVX512 inline D fast_log(D x) {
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
MRFMESH_AVX512 inline void sincos_2pi(D u, D& c, D& s) {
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
MRFMESH_AVX512 void box_muller(const std::uint64_t (*bits)[W], double (*z)[W]) {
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

// model::edge_potential for the priors the batch serves.
template <Prior P>
MRFMESH_AVX512 inline D potential(const D3& n1, const D3& n2) {
  static_assert(P == Prior::Quadratic || P == Prior::Sqrt);
  if constexpr (P == Prior::Quadratic) return squared_norm(n1 - n2);
  else return sqrt(squared_norm(n1 - n2));
}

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

// eps_e * change, delta_for's weighting of a potential's change.
MRFMESH_AVX512 inline D weighted(const Model& m, M in, I e, D change) {
  return m.unit_weights ? change : gather(in, e, m.eps) * change;
}

struct Buffers {
  double *ax, *ay, *az, *bx, *by, *bz, *nx, *ny, *nz, *area, *inner, *outer;
};

// The new normal of ring slot `slot` of each lane, from the buffers of delta_for's first loop
// (slots < faces). Masked loads slot by slot instead of gathers: a gather costs ~8 cycles on
// this hardware, a masked load ~1, and a ring rarely has more than 6-8 faces.
MRFMESH_AVX512 inline D3 slot_normal(const Buffers& b, int faces, I slot) {
  D3 n{load(b.nx), load(b.ny), load(b.nz)};
  for (int i = 1; i < faces; ++i) {
    const M at = _mm256_cmpeq_epi32_mask(slot, splat_i(i));
    n.x = _mm512_mask_loadu_pd(n.x, at, b.nx + i * W);
    n.y = _mm512_mask_loadu_pd(n.y, at, b.ny + i * W);
    n.z = _mm512_mask_loadu_pd(n.z, at, b.nz + i * W);
  }
  return n;
}

// Proposal and energy change of `count` vertices `lanes` (the rest of the lanes idle):
// propose() with Proposal::Normal followed by LocalEnergy::delta_for<P>, lane by lane the
// same operations. Writes the proposals to p, the changes to delta and, for commit, the new
// normals, areas and potentials to the buffers.
template <Prior P>
MRFMESH_AVX512 void propose_and_delta(const Model& m, const int* lanes, int count, const double (*z)[W],
                                      const Buffers& b, double (*p)[W], double* delta) {
  const M live = static_cast<M>((1u << count) - 1);
  const I v = load_i(lanes);
  const I v1 = add(v, splat_i(1));
  const I ring_begin = gather_i(live, v, m.ring_begin);
  const I faces = _mm256_sub_epi32(gather_i(live, v1, m.ring_begin), ring_begin);
  const I first = gather_i(live, v, m.stencil_begin);
  const I inner_end = gather_i(live, v, m.inner_end);
  const I inners = _mm256_sub_epi32(inner_end, first);
  const I outers = _mm256_sub_epi32(gather_i(live, v1, m.stencil_begin), inner_end);
  alignas(32) int count_of[3][W];
  _mm256_store_si256(reinterpret_cast<__m256i*>(count_of[0]), faces);
  _mm256_store_si256(reinterpret_cast<__m256i*>(count_of[1]), inners);
  _mm256_store_si256(reinterpret_cast<__m256i*>(count_of[2]), outers);
  int max_faces = 0, max_inner = 0, max_outer = 0;
  for (int l = 0; l < count; ++l) {
    max_faces = std::max(max_faces, count_of[0][l]);
    max_inner = std::max(max_inner, count_of[1][l]);
    max_outer = std::max(max_outer, count_of[2][l]);
  }
  const D3 here = gather3(live, v, m.V);

  // vertex_normal() (proposal.cpp): sum of the corner angles times the cached unit normals of
  // the ring faces. The ring's corners are kept for the energy change below.
  D3 n{zero(), zero(), zero()};
  for (int i = 0; i < max_faces; ++i) {
    const M in = live & greater_i(faces, i);
    const I r = times3(add(ring_begin, splat_i(i)));
    I f, a;
    gather_pair(in, r, m.ring, f, a);
    const D3 A = gather3(in, a, m.V);
    const D3 B = gather3(in, gather_i(in, add(r, splat_i(2)), m.ring), m.V);
    store(b.ax + i * W, A.x), store(b.ay + i * W, A.y), store(b.az + i * W, A.z);
    store(b.bx + i * W, B.x), store(b.by + i * W, B.y), store(b.bz + i * W, B.z);
    const D phi = atan2_nonneg(gather(in, f, m.face_area2), dot(A - here, B - here));  // corner_at()
    const D3 fn = gather3(in, f, m.face_normal);
    n.x = _mm512_mask_add_pd(n.x, in, n.x, phi * fn.x);
    n.y = _mm512_mask_add_pd(n.y, in, n.y, phi * fn.y);
    n.z = _mm512_mask_add_pd(n.z, in, n.z, phi * fn.z);
  }
  n = unit_or_zero(n, sqrt(squared_norm(n)));

  // propose(), Proposal::Normal: a step along n and in its tangent plane (orthogonal() picks
  // the tangent from n x UnitX or n x UnitY); isotropic where n is zero (n.isZero()).
  const D tiny = splat(1e-12);  // Eigen's dummy_precision, the bound of isZero
  const M no_normal = less_equal(abs(n.x), tiny) & less_equal(abs(n.y), tiny) & less_equal(abs(n.z), tiny);
  const M use_x = less(abs(n.x), splat(0.9));
  const D3 axis{select(use_x, splat(1.0), zero()), select(use_x, zero(), splat(1.0)), zero()};
  const D3 t = cross(n, axis);
  const D3 t1 = t * (splat(1.0) / sqrt(squared_norm(t)));
  const D3 t2 = cross(n, t1);
  const D z0 = load(z[0]), z1 = load(z[1]), z2 = load(z[2]);
  const D3 along = (here + (splat(m.sigma_n) * z0) * n) + splat(m.sigma_t) * (z1 * t1 + z2 * t2);
  const D3 isotropic = here + splat(m.sigma_n) * D3{z0, z1, z2};
  const D3 q = select(no_normal, isotropic, along);
  store(p[0], q.x), store(p[1], q.y), store(p[2], q.z);

  // LocalEnergy::delta_for<P> (thesis 6.6): new normals of the ring faces, then the changed
  // potentials of the inner and outer stencil edges, each lane summing in its own order.
  for (int i = 0; i < max_faces; ++i) {
    const D3 A = load3(b.ax + i * W, b.ay + i * W, b.az + i * W) - q;
    const D3 B = load3(b.bx + i * W, b.by + i * W, b.bz + i * W) - q;
    const D3 c = cross(A, B);
    const D len = sqrt(squared_norm(c));
    const D3 u = unit_or_zero(c, len);
    store(b.area + i * W, len), store(b.nx + i * W, u.x), store(b.ny + i * W, u.y), store(b.nz + i * W, u.z);
  }
  D d = zero();
  for (int k = 0; k < max_inner; ++k) {  // incident edges: both normals new
    const M in = live & greater_i(inners, k);
    const I j = times3(add(first, splat_i(k)));
    I e, slot;
    gather_pair(in, j, m.stencil, e, slot);
    const D f = potential<P>(slot_normal(b, max_faces, slot),
                             slot_normal(b, max_faces, gather_i(in, add(j, splat_i(2)), m.stencil)));
    store(b.inner + k * W, f);
    d = _mm512_mask_add_pd(d, in, d, weighted(m, in, e, f - gather(in, e, m.potential)));
  }
  for (int k = 0; k < max_outer; ++k) {  // opposite edges: one new normal
    const M in = live & greater_i(outers, k);
    const I j = times3(add(inner_end, splat_i(k)));
    I e, slot;
    gather_pair(in, j, m.stencil, e, slot);
    const D f = potential<P>(slot_normal(b, max_faces, slot),
                             gather3(in, gather_i(in, add(j, splat_i(2)), m.stencil), m.face_normal));
    store(b.outer + k * W, f);
    d = _mm512_mask_add_pd(d, in, d, weighted(m, in, e, f - gather(in, e, m.potential)));
  }
  const D3 v0 = gather3(live, v, m.V0);  // model::likelihood at p and at the current position
  const D alpha = splat(m.alpha);
  store(delta, (d + alpha * squared_norm(v0 - q)) - alpha * squared_norm(v0 - here));
}

}  // namespace

VertexBatch::VertexBatch(const LocalEnergy& energy)
    : max_faces_(energy.max_faces_), max_stencil_(energy.max_stencil_) {
  for (auto* a : {&ax_, &ay_, &az_, &bx_, &by_, &bz_, &nx_, &ny_, &nz_, &area_}) a->resize(std::size_t(max_faces_) * W);
  for (auto* a : {&inner_, &outer_}) a->resize(std::size_t(max_stencil_) * W);
}

bool VertexBatch::applies(Proposal proposal, Prior prior) {
  static const bool cpu = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                          __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
  return cpu && proposal == Proposal::Normal && (prior == Prior::Quadratic || prior == Prior::Sqrt) &&
         !std::getenv("MRFMESH_NO_SIMD");
}

int VertexBatch::moves(VertexSampler& sampler, std::span<const int> members, std::uint64_t sweep, double T) {
  int accepted = 0, count = 0;
  for (int v : members) {
    if (!sampler.movable[v]) continue;
    lanes_[count++] = v;
    if (count == W) accepted += run(sampler, count, sweep, T), count = 0;
  }
  if (count) accepted += run(sampler, count, sweep, T);
  return accepted;
}

int VertexBatch::run(VertexSampler& sampler, int count, std::uint64_t sweep, double T) {
  LocalEnergy& e = sampler.energy;
  for (int l = count; l < W; ++l) lanes_[l] = lanes_[0];  // idle lanes: a valid index, masked anyway
  // RandomStream::proposal_numbers() for the eight lanes.
  philox(sampler.proposal_rng.key(), sweep, lanes_, bits_);
  box_muller(bits_, z_);
  for (int l = 0; l < count; ++l) u_[l] = RandomStream::acceptance_uniform(bits_[2][l]);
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
  const Buffers b{ax_.data(), ay_.data(), az_.data(), bx_.data(), by_.data(), bz_.data(),
                  nx_.data(), ny_.data(), nz_.data(), area_.data(), inner_.data(), outer_.data()};
  if (e.prior_.prior == Prior::Quadratic)
    propose_and_delta<Prior::Quadratic>(model, lanes_, count, z_, b, p_, delta_);
  else
    propose_and_delta<Prior::Sqrt>(model, lanes_, count, z_, b, p_, delta_);

  // Metropolis test and LocalEnergy::commit lane by lane, from the batch's buffers.
  int accepted = 0;
  for (int l = 0; l < count; ++l) {
    if (!metropolis_accept(delta_[l], T, u_[l])) continue;
    ++accepted;
    const int v = lanes_[l];
    for (int c = 0; c < 3; ++c) sampler.V(v, c) = p_[c][l];
    const auto ring = e.ring(v);
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const std::size_t k = i * W + l;
      e.face_normal_[ring[i].f] = Vec3(nx_[k], ny_[k], nz_[k]);
      e.face_area2_[ring[i].f] = area_[k];
    }
    const int first = e.stencil_begin_[v], inner_end = e.inner_end_[v], last = e.stencil_begin_[v + 1];
    for (int j = first; j < inner_end; ++j) e.edge_potential_[e.stencil_[j].e] = inner_[(j - first) * W + l];
    for (int j = inner_end; j < last; ++j) e.edge_potential_[e.stencil_[j].e] = outer_[(j - inner_end) * W + l];
  }
  return accepted;
}

}  // namespace mrfmesh::sample
