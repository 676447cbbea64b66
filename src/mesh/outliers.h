#pragma once
// Impulsive noise: vertices thrown far off the surface (scanner outliers, spikes). A vertex is
// an outlier when the surface its neighbours describe predicts it much further away than the
// noise explains: its height above a quadric height field fitted to its two-ring without it
// (leave one out), in the frame of that two-ring's principal axes, trimmed once of points
// beyond 3 of its own residual RMS (another outlier among them), exceeds
//   z max(s, sigma) sqrt(1 + h),
// s the trimmed fit's residual RMS, sigma the measured noise, h the fit's leverage at the
// vertex (the variance of the prediction there: large where the fit extrapolates, e.g. on a
// thin limb whose two-ring wraps around it), and z the family-wise two-sided Gaussian quantile
// for p = 0.01 / #V (one false alarm in a hundred meshes of pure Gaussian noise). The two-ring
// must itself be a smooth surface within the noise (s at most the family-wise upper quantile
// of sigma sqrt(chi2_nu / nu), the same z), or it predicts nothing and the vertex is left
// alone: a feature of a clean part, whose neighbours no quadric fits, is shape, not an
// outlier. An outlier is moved onto the fit (along the frame's normal by its height); the
// test is repeated on the two-rings that hold a moved vertex until none moves (at most
// kMaxPasses). The default replaces the outliers before both of its models: its Gaussian risk
// and discrepancy measure the noise by a low quantile, which sees the Gaussian part only
// (docs/defaults.md, step 0).
// Internal to src/.

#include <algorithm>
#include <vector>

#include "mrfmesh/mesh.h"
#include "mrfmesh/topology.h"
#include "util/threads.h"

namespace mrfmesh::outliers {

inline constexpr int kMaxPasses = 10;
inline constexpr double kFamilyWiseP = 0.01;

/// An outlier and where it goes.
struct Replacement {
  int vertex = 0;
  Vec3 position = Vec3::Zero();
};

/// z with P(|N(0, 1)| > z) = kFamilyWiseP / n.
double family_wise_z(int n);

/// The test of vertex v of X (#V by 3, faces F, t built from F): true with its new position
/// when it is an outlier. sigma: the noise in X's units; z: family_wise_z. The two-ring is
/// visited in t's vertex order (a block's order is the whole mesh's, so the bits agree).
/// `ring` is scratch.
bool test_vertex(const Topology& t, const Positions& X, int v, double sigma, double z, Vec3& position,
                 std::vector<int>& ring);

/// |n . (x_v - mean of its neighbours)|, n the unit area-weighted normal of v's faces (infinity
/// without a frame): the screen before test_vertex.
double umbrella_offset(const Topology& t, const Positions& X, const Triangles& F, int v);

/// The rule for one vertex: past the screen (umbrella_offset above half the threshold z
/// sigma) and test_vertex. Arguments as test_vertex's; F: the faces t was built from.
bool is_outlier(const Topology& t, const Positions& X, const Triangles& F, int v, double sigma, double z, Vec3& position,
                std::vector<int>& ring);

/// One pass's finds (sorted by vertex) into `all` (sorted): a vertex moved again keeps its
/// latest position.
void merge_pass(std::vector<Replacement>& all, const std::vector<Replacement>& now);

/// The closed two-rings of the moved vertices (sorted, once each), from the vertex-face lists
/// and the faces: the only tests of the next pass whose inputs changed (two-rings are
/// symmetric: u is in v's iff v is in u's).
std::vector<int> two_rings_of(const Csr& vertex_faces, const Triangles& F, const std::vector<Replacement>& moved);

/// The rule (is_outlier) on the vertices `tested` of X (t built from F), in parallel: the
/// finds, as (global(v), position), appended to `found` in the order of `tested`.
template <class Global>
void test_candidates(const Topology& t, const Positions& X, const Triangles& F, const std::vector<int>& tested,
                     double sigma, double z, int threads, Global&& global, std::vector<Replacement>& found) {
  std::vector<std::vector<Replacement>> per_thread(threads);
#pragma omp parallel num_threads(threads)
  {
    std::vector<int> ring;
    std::vector<Replacement>& mine = per_thread[util::thread_index()];
#pragma omp for schedule(dynamic, 256)
    for (size_t i = 0; i < tested.size(); ++i) {
      Vec3 p;
      if (is_outlier(t, X, F, tested[i], sigma, z, p, ring)) mine.push_back({global(tested[i]), p});
    }
  }
  for (const auto& f : per_thread) found.insert(found.end(), f.begin(), f.end());
}

/// The passes, one driver for the whole mesh and for blocks: `pass(candidates, all, found)`
/// appends one pass's finds to `found` (candidates null on the first pass: every vertex; all:
/// the replacements so far, sorted, which the pass's positions must carry); `next(now)` gives
/// the next pass's candidates from a pass's finds (sorted by vertex): two_rings_of them. The
/// passes stop when one finds nothing, or after kMaxPasses. The result is sorted by vertex.
template <class Next, class Pass>
std::vector<Replacement> run_passes(Next&& next, Pass&& pass) {
  std::vector<Replacement> all;
  std::vector<int> candidates;
  for (int p = 0; p < kMaxPasses; ++p) {
    std::vector<Replacement> now;
    pass(p == 0 ? nullptr : &candidates, all, now);
    if (now.empty()) break;
    // Jacobi: every test of a pass read the positions from before it.
    std::sort(now.begin(), now.end(), [](const Replacement& a, const Replacement& b) { return a.vertex < b.vertex; });
    merge_pass(all, now);
    candidates = next(now);
  }
  return all;
}

/// The outliers of the whole mesh (passes as above), sorted by vertex; pinned vertices (sorted)
/// never move. sigma in mean edge lengths l; threads as elsewhere.
std::vector<Replacement> find(const Mesh& mesh, const Topology& t, double sigma, double l, const std::vector<int>& pinned,
                              int threads);

/// X.row(r.vertex) = r.position for every replacement.
void apply(const std::vector<Replacement>& replacements, Positions& X);

}  // namespace mrfmesh::outliers
