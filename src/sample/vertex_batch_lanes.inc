// The lanes of the batched vertex move (vertex_batch.h), written once for any vector width:
// vertex_batch.cpp includes this file once per instruction set, after defining W (lanes),
// D (doubles), I (ints), M (lane mask), MRFMESH_TARGET and the helpers these use (splat,
// select, gather, mask_add, ...). Every function mirrors a scalar one, operation by
// operation; test VertexBatch.SameBitsAsScalarSweep checks that the bits agree.
// NOLINT(build/header_guard): included several times on purpose.

struct D3 {
  D x, y, z;
};

// Row `row` of a row-major #rows x 3 array of doubles.
MRFMESH_TARGET inline D3 gather3(M m, I row, const double* base) {
  const I i = times3(row);
  return {gather(m, i, base), gather(m, i, base + 1), gather(m, i, base + 2)};
}
MRFMESH_TARGET inline D3 load3(const double* x, const double* y, const double* z) { return {load(x), load(y), load(z)}; }

// Eigen's Vector3d operations as the scalar build evaluates them (SSE2 packets of two): sums
// of three terms left to right, (x + y) + z; cross products by the textbook formula.
MRFMESH_TARGET inline D3 operator-(const D3& a, const D3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
MRFMESH_TARGET inline D3 operator+(const D3& a, const D3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
MRFMESH_TARGET inline D3 operator*(D s, const D3& a) { return {s * a.x, s * a.y, s * a.z}; }
MRFMESH_TARGET inline D3 operator*(const D3& a, D s) { return {a.x * s, a.y * s, a.z * s}; }
MRFMESH_TARGET inline D dot(const D3& a, const D3& b) { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
MRFMESH_TARGET inline D squared_norm(const D3& a) { return (a.x * a.x + a.y * a.y) + a.z * a.z; }
MRFMESH_TARGET inline D3 cross(const D3& a, const D3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
MRFMESH_TARGET inline D3 select(M m, const D3& a, const D3& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}
// n * (1 / len) where len > 0, else zero: the unit normal of LocalEnergy::delta_for and
// vertex_normal().
MRFMESH_TARGET inline D3 unit_or_zero(const D3& n, D len) {
  const D inv = splat(1.0) / len;
  const M positive = greater(len, zero());
  return select(positive, n * inv, D3{zero(), zero(), zero()});
}

// fast::atan2_nonneg (fast_math.h), lane by lane.
MRFMESH_TARGET inline D atan2_nonneg(D s, D c) {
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

// model::edge_potential for the priors the batch serves.
template <Prior P>
MRFMESH_TARGET inline D potential(const D3& n1, const D3& n2) {
  static_assert(P == Prior::Quadratic || P == Prior::Sqrt);
  if constexpr (P == Prior::Quadratic) return squared_norm(n1 - n2);
  else return sqrt(squared_norm(n1 - n2));
}

// eps_e * change, delta_for's weighting of a potential's change.
MRFMESH_TARGET inline D weighted(const Model& m, M in, I e, D change) {
  return m.unit_weights ? change : gather(in, e, m.eps) * change;
}

// The new normal of ring slot `slot` of each lane, from the buffers of delta_for's first loop
// (slots < faces). Masked loads slot by slot instead of gathers: a gather of eight took ~2.4 ns
// on the development machine (bench/README.md), a masked load a fraction of that, and a ring
// rarely has more than 6-8 faces.
MRFMESH_TARGET inline D3 slot_normal(const Buffers& b, int faces, I slot) {
  D3 n{load(b.nx), load(b.ny), load(b.nz)};
  for (int i = 1; i < faces; ++i) {
    const M at = equal_i(slot, i);
    n.x = masked_load(n.x, at, b.nx + i * W);
    n.y = masked_load(n.y, at, b.ny + i * W);
    n.z = masked_load(n.z, at, b.nz + i * W);
  }
  return n;
}

// Proposal and energy change of `count` vertices `lanes` (the rest of the lanes idle):
// propose() with Proposal::Normal followed by LocalEnergy::delta_for<P>, lane by lane the
// same operations. Writes the proposals to p, the changes to delta and, for commit, the new
// normals, areas and potentials to the buffers.
template <Prior P>
MRFMESH_TARGET void propose_and_delta(const Model& m, const int* lanes, int count, const double* const* z,
                                      const Buffers& b, double* const* p, double* delta) {
  const M live = live_mask(count);
  const I v = load_lanes(lanes);
  const I v1 = add(v, splat_i(1));
  const I ring_begin = gather_i(live, v, m.ring_begin);
  const I faces = sub_i(gather_i(live, v1, m.ring_begin), ring_begin);
  const I first = gather_i(live, v, m.stencil_begin);
  const I inner_end = gather_i(live, v, m.inner_end);
  const I inners = sub_i(inner_end, first);
  const I outers = sub_i(gather_i(live, v1, m.stencil_begin), inner_end);
  int count_of[3][W];
  to_ints(faces, count_of[0]), to_ints(inners, count_of[1]), to_ints(outers, count_of[2]);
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
    const M in = both(live, greater_i(faces, i));
    const I r = times3(add(ring_begin, splat_i(i)));
    I f, a;
    gather_pair(in, r, m.ring, f, a);
    const D3 A = gather3(in, a, m.V);
    const D3 B = gather3(in, gather_i(in, add(r, splat_i(2)), m.ring), m.V);
    store(b.ax + i * W, A.x), store(b.ay + i * W, A.y), store(b.az + i * W, A.z);
    store(b.bx + i * W, B.x), store(b.by + i * W, B.y), store(b.bz + i * W, B.z);
    const D phi = atan2_nonneg(gather(in, f, m.face_area2), dot(A - here, B - here));  // corner_at()
    const D3 fn = gather3(in, f, m.face_normal);
    n.x = mask_add(n.x, in, phi * fn.x);
    n.y = mask_add(n.y, in, phi * fn.y);
    n.z = mask_add(n.z, in, phi * fn.z);
  }
  n = unit_or_zero(n, sqrt(squared_norm(n)));

  // propose(), Proposal::Normal: a step along n and in its tangent plane (orthogonal() picks
  // the tangent from n x UnitX or n x UnitY); isotropic where n is zero (n.isZero()).
  const D tiny = splat(1e-12);  // Eigen's dummy_precision, the bound of isZero
  const M no_normal = both(both(less_equal(abs(n.x), tiny), less_equal(abs(n.y), tiny)), less_equal(abs(n.z), tiny));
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
    const M in = both(live, greater_i(inners, k));
    const I j = times3(add(first, splat_i(k)));
    I e, slot;
    gather_pair(in, j, m.stencil, e, slot);
    const D f = potential<P>(slot_normal(b, max_faces, slot),
                             slot_normal(b, max_faces, gather_i(in, add(j, splat_i(2)), m.stencil)));
    store(b.inner + k * W, f);
    d = mask_add(d, in, weighted(m, in, e, f - gather(in, e, m.potential)));
  }
  for (int k = 0; k < max_outer; ++k) {  // opposite edges: one new normal
    const M in = both(live, greater_i(outers, k));
    const I j = times3(add(inner_end, splat_i(k)));
    I e, slot;
    gather_pair(in, j, m.stencil, e, slot);
    const D f = potential<P>(slot_normal(b, max_faces, slot),
                             gather3(in, gather_i(in, add(j, splat_i(2)), m.stencil), m.face_normal));
    store(b.outer + k * W, f);
    d = mask_add(d, in, weighted(m, in, e, f - gather(in, e, m.potential)));
  }
  const D3 v0 = gather3(live, v, m.V0);  // model::likelihood at p and at the current position
  const D alpha = splat(m.alpha);
  store(delta, (d + alpha * squared_norm(v0 - q)) - alpha * squared_norm(v0 - here));
}

