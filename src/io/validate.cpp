// Validation and repair of a polygon soup, one step per function, in the order of
// docs/input.md. Each step either leaves the data alone or records one repair line.
// Sorting (not hashing) finds equal keys everywhere, so results never depend on a hash.

#include "io/validate.h"

#include <algorithm>
#include <bit>
#include <climits>
#include <numeric>
#include <optional>
#include <tuple>

#include <fmt/format.h>
#include <fmt/ranges.h>  // fmt::join

#include "io/io_common.h"

namespace mrfmesh::io {

namespace {

using Point = std::array<double, 3>;
using Tri = std::array<int, 3>;

struct Work {
  const std::string& path;
  int base;  // added to vertex numbers in messages
  std::vector<Point> points;
  std::vector<Tri> tris;
  std::vector<std::string> repairs;
  bool renumbered = false;
  // Where each point and triangle came from in the soup (its attributes follow them).
  std::vector<int> point_source;
  std::vector<int> tri_source;
  std::vector<Tri> tri_corners;  // per triangle corner, its corner in the soup (an offset into soup.indices)
};

[[noreturn]] void no_faces(const Work& w, std::string_view why = {}) { fail(w.path, fmt::format("the mesh has no faces{}", why)); }

// Items ordered by bucket(item) in [0, num_buckets) with a counting sort, then by `less`
// within each bucket. Buckets are vertex numbers here, so they hold a handful of items
// each: much faster than one global sort of millions of items.
template <class T, class Bucket, class Less>
std::vector<T> bucket_sort(const std::vector<T>& items, int num_buckets, Bucket bucket, Less less) {
  std::vector<std::size_t> offsets(static_cast<std::size_t>(num_buckets) + 1, 0);
  for (const T& x : items) ++offsets[bucket(x) + 1];
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<T> sorted(items.size());
  std::vector<std::size_t> fill(offsets.begin(), offsets.end() - 1);
  for (const T& x : items) sorted[fill[bucket(x)]++] = x;
  for (int b = 0; b < num_buckets; ++b)
    std::sort(sorted.begin() + static_cast<std::ptrdiff_t>(offsets[b]),
              sorted.begin() + static_cast<std::ptrdiff_t>(offsets[b + 1]), less);
  return sorted;
}

// ---- a. STL welding -------------------------------------------------------------------

// Bit patterns of a point with -0 read as +0: the same position written by two facets as
// 0 and -0 is the same vertex (NaN cannot occur, the parsers reject it).
std::array<std::uint64_t, 3> position_key(const Point& p) {
  return {std::bit_cast<std::uint64_t>(p[0] + 0.0), std::bit_cast<std::uint64_t>(p[1] + 0.0),
          std::bit_cast<std::uint64_t>(p[2] + 0.0)};
}

void weld_stl_corners(PolygonSoup& soup, Work& w) {
  const int n = static_cast<int>(soup.points.size());
  struct Keyed {
    std::array<std::uint64_t, 3> key;
    int corner;
  };
  std::vector<Keyed> keyed(n);
  for (int i = 0; i < n; ++i) keyed[i] = {position_key(soup.points[i]), i};
  // Ties broken by index, so the first corner of a group is its representative.
  std::sort(keyed.begin(), keyed.end(), [](const Keyed& a, const Keyed& b) {
    return a.key != b.key ? a.key < b.key : a.corner < b.corner;
  });
  std::vector<int> representative(n);
  for (int i = 0; i < n; ++i)
    representative[keyed[i].corner] =
        (i > 0 && keyed[i].key == keyed[i - 1].key) ? representative[keyed[i - 1].corner] : keyed[i].corner;

  // Number the vertices in the order their first corner appears.
  std::vector<int> vertex_of(n, -1);
  for (int& index : soup.indices) {
    const int r = representative[index];
    if (vertex_of[r] < 0) {
      vertex_of[r] = static_cast<int>(w.points.size());
      w.points.push_back(soup.points[r]);
    }
    index = vertex_of[r];
  }
  // Informational: STL has no vertex order of its own, so nothing was renumbered.
  w.repairs.push_back(fmt::format("merged {} into {}", count_of(n, "STL corner", "STL corners"),
                                  count_of(w.points.size(), "vertex", "vertices")));
}

// ---- b. triangulation -----------------------------------------------------------------

double squared_distance(const Point& a, const Point& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

void triangulate(const PolygonSoup& soup, Work& w) {
  int polygons = 0, produced = 0;
  w.tris.reserve(soup.num_polygons());
  for (int f = 0; f < soup.num_polygons(); ++f) {
    const int* c = soup.indices.data() + soup.polygon_offsets[f];
    const int n = soup.polygon_offsets[f + 1] - soup.polygon_offsets[f];
    const int o = soup.polygon_offsets[f];
    if (n == 3) {
      w.tris.push_back({c[0], c[1], c[2]});
      w.tri_source.push_back(f);
      w.tri_corners.push_back({o, o + 1, o + 2});
      continue;
    }
    ++polygons;
    produced += n - 2;
    if (n == 4) {
      // The shorter diagonal gives the better-shaped pair of triangles.
      const auto& p = w.points;
      if (squared_distance(p[c[0]], p[c[2]]) <= squared_distance(p[c[1]], p[c[3]])) {
        w.tris.push_back({c[0], c[1], c[2]});
        w.tris.push_back({c[0], c[2], c[3]});
        w.tri_corners.push_back({o, o + 1, o + 2});
        w.tri_corners.push_back({o, o + 2, o + 3});
      } else {
        w.tris.push_back({c[0], c[1], c[3]});
        w.tris.push_back({c[1], c[2], c[3]});
        w.tri_corners.push_back({o, o + 1, o + 3});
        w.tri_corners.push_back({o + 1, o + 2, o + 3});
      }
    } else {
      for (int k = 1; k + 1 < n; ++k) {
        w.tris.push_back({c[0], c[k], c[k + 1]});
        w.tri_corners.push_back({o, o + k, o + k + 1});
      }
    }
    w.tri_source.resize(w.tris.size(), f);  // each triangle of the polygon has its values
  }
  if (polygons > 0)
    w.repairs.push_back(fmt::format("triangulated {} with 4+ corners into {}", count_of(polygons, "polygon", "polygons"),
                                    count_of(produced, "triangle", "triangles")));
}

// ---- c. degenerate faces, d. duplicates -----------------------------------------------

void remove_repeated_corners(Work& w) {
  const std::size_t before = w.tris.size();
  std::size_t kept = 0;
  for (std::size_t f = 0; f < before; ++f) {
    const Tri& t = w.tris[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    w.tris[kept] = t;
    w.tri_corners[kept] = w.tri_corners[f];
    w.tri_source[kept++] = w.tri_source[f];
  }
  w.tris.resize(kept);
  w.tri_corners.resize(kept);
  w.tri_source.resize(kept);
  const std::size_t removed = before - kept;
  if (removed > 0)
    w.repairs.push_back(fmt::format("removed {} with a repeated vertex", count_of(removed, "face", "faces")));
}

void remove_duplicate_faces(Work& w) {
  // Same vertex set = same face, whatever the rotation or orientation: keep the first.
  const int n = static_cast<int>(w.tris.size());
  std::vector<std::pair<Tri, int>> keyed(n);
  for (int f = 0; f < n; ++f) {
    Tri key = w.tris[f];
    std::sort(key.begin(), key.end());
    keyed[f] = {key, f};
  }
  keyed = bucket_sort(keyed, static_cast<int>(w.points.size()), [](const auto& k) { return k.first[0]; },
                      [](const auto& a, const auto& b) { return a < b; });
  std::vector<char> duplicate(n, 0);
  for (int i = 1; i < n; ++i)
    if (keyed[i].first == keyed[i - 1].first) duplicate[keyed[i].second] = 1;
  const int removed = static_cast<int>(std::count(duplicate.begin(), duplicate.end(), 1));
  if (removed == 0) return;
  std::vector<Tri> kept;
  std::vector<int> kept_source;
  std::vector<Tri> kept_corners;
  kept.reserve(n - removed);
  kept_source.reserve(n - removed);
  kept_corners.reserve(n - removed);
  for (int f = 0; f < n; ++f)
    if (!duplicate[f]) {
      kept.push_back(w.tris[f]);
      kept_source.push_back(w.tri_source[f]);
      kept_corners.push_back(w.tri_corners[f]);
    }
  w.tris = std::move(kept);
  w.tri_source = std::move(kept_source);
  w.tri_corners = std::move(kept_corners);
  w.repairs.push_back(fmt::format("removed {}", count_of(removed, "duplicate face", "duplicate faces")));
}

// Zero-area faces are kept: the smoother moves their vertices apart, while removing them
// would punch holes. Only exact zeros are reported; the note is informational.
std::optional<std::string> zero_area_note(const Work& w) {
  int zero = 0;
  for (const Tri& t : w.tris) {
    const Point &a = w.points[t[0]], &b = w.points[t[1]], &c = w.points[t[2]];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double nx = u[1] * v[2] - u[2] * v[1], ny = u[2] * v[0] - u[0] * v[2], nz = u[0] * v[1] - u[1] * v[0];
    if (nx == 0 && ny == 0 && nz == 0) ++zero;
  }
  if (zero == 0) return std::nullopt;
  return fmt::format("{} zero area (kept)", zero == 1 ? "1 face has" : fmt::format("{} faces have", zero));
}

// ---- e. edges -------------------------------------------------------------------------

// Two faces sharing an edge. same_direction: both run lo -> hi (or both hi -> lo), i.e.
// their orientations disagree.
struct Adjacency {
  int f0, f1;
  int lo, hi;
  bool same_direction;
};

std::vector<Adjacency> edge_adjacency(const Work& w) {
  struct Side {
    int lo, hi, face;
    bool forward;  // the face runs lo -> hi
  };
  std::vector<Side> sides;
  sides.reserve(3 * w.tris.size());
  for (int f = 0; f < static_cast<int>(w.tris.size()); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int a = w.tris[f][k], b = w.tris[f][(k + 1) % 3];
      sides.push_back({std::min(a, b), std::max(a, b), f, a < b});
    }
  }
  sides = bucket_sort(sides, static_cast<int>(w.points.size()), [](const Side& x) { return x.lo; },
                      [](const Side& x, const Side& y) { return std::tie(x.hi, x.face) < std::tie(y.hi, y.face); });

  std::vector<Adjacency> adjacent;
  adjacent.reserve(sides.size() / 2);  // closed manifold: every edge has two sides
  std::size_t non_manifold = 0, first_bad = 0, first_bad_size = 0;
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i + 1;
    while (j < sides.size() && sides[j].lo == sides[i].lo && sides[j].hi == sides[i].hi) ++j;
    if (j - i == 2) adjacent.push_back({sides[i].face, sides[i + 1].face, sides[i].lo, sides[i].hi,
                                        sides[i].forward == sides[i + 1].forward});
    if (j - i > 2 && non_manifold++ == 0) {
      first_bad = i;
      first_bad_size = j - i;
    }
    i = j;
  }
  if (non_manifold > 0) {
    const Side& s = sides[first_bad];
    fail(w.path, fmt::format("non-manifold edge ({}, {}) is shared by {} faces ({} in total; it runs from ({}) to ({}))",
                             s.lo + w.base, s.hi + w.base, first_bad_size,
                             count_of(non_manifold, "non-manifold edge", "non-manifold edges"),
                             fmt::join(w.points[s.lo], ", "), fmt::join(w.points[s.hi], ", ")));
  }
  return adjacent;
}

// ---- f. non-manifold vertices ---------------------------------------------------------

int find_root(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

int corner_of(const Tri& t, int v) { return t[0] == v ? 0 : t[1] == v ? 1 : 2; }

struct Split {
  int vertices = 0;  // non-manifold vertices
  int copies = 0;    // copies appended at the end of the vertex array
};

Split split_nonmanifold_vertices(Work& w, const std::vector<Adjacency>& adjacent) {
  // Corners 3f+k are grouped into fans: the corners of v in two faces sharing an edge at v
  // belong to the same fan. A vertex with more than one fan is a pinch point (bowtie).
  const int num_corners = static_cast<int>(3 * w.tris.size());
  std::vector<int> parent(num_corners);
  std::iota(parent.begin(), parent.end(), 0);
  for (const Adjacency& a : adjacent) {
    for (int v : {a.lo, a.hi}) {
      const int c0 = 3 * a.f0 + corner_of(w.tris[a.f0], v), c1 = 3 * a.f1 + corner_of(w.tris[a.f1], v);
      parent[find_root(parent, c0)] = find_root(parent, c1);
    }
  }
  // In face order: the fan met first keeps the vertex, every other fan gets a copy.
  const int original = static_cast<int>(w.points.size());
  std::vector<int> fan_of_vertex(original, -1);  // root of the fan that keeps the vertex
  std::vector<int> copy_of_fan(num_corners, -1);
  std::vector<char> was_split(original, 0);
  Split split;
  for (int c = 0; c < num_corners; ++c) {
    int& v = w.tris[c / 3][c % 3];
    const int root = find_root(parent, c);
    if (fan_of_vertex[v] < 0) fan_of_vertex[v] = root;
    if (fan_of_vertex[v] == root) continue;
    if (copy_of_fan[root] < 0) {
      copy_of_fan[root] = static_cast<int>(w.points.size());
      const Point p = w.points[v];  // a copy: push_back may reallocate
      w.points.push_back(p);
      w.point_source.push_back(w.point_source[v]);  // the copy carries the vertex's values
      ++split.copies;
      if (!was_split[v]) {
        was_split[v] = 1;
        ++split.vertices;
      }
    }
    v = copy_of_fan[root];
  }
  if (split.copies > 0) w.renumbered = true;
  return split;
}

// Written after the last step, so that the copies are named by their final numbers (they
// stay at the end of the array when unreferenced vertices are removed).
std::string describe_split(const Split& split, const Work& w) {
  const int last = static_cast<int>(w.points.size()) - 1 + w.base;
  const int first = last - split.copies + 1;
  const std::string copies = split.copies == 1 ? fmt::format("copy appended as vertex {}", first)
                                               : fmt::format("copies appended as vertices {}-{}", first, last);
  return fmt::format("split {} into {} ({})", count_of(split.vertices, "non-manifold vertex", "non-manifold vertices"),
                     split.vertices + split.copies, copies);
}

// ---- g. orientation -------------------------------------------------------------------

void orient(Work& w, const std::vector<Adjacency>& adjacent) {
  const int n = static_cast<int>(w.tris.size());
  // Neighbours of each face as CSR: (adjacency index) per face.
  std::vector<int> offsets(n + 1, 0), links(2 * adjacent.size());
  for (const Adjacency& a : adjacent) {
    ++offsets[a.f0 + 1];
    ++offsets[a.f1 + 1];
  }
  std::partial_sum(offsets.begin(), offsets.end(), offsets.begin());
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (int i = 0; i < static_cast<int>(adjacent.size()); ++i) {
    links[fill[adjacent[i].f0]++] = i;
    links[fill[adjacent[i].f1]++] = i;
  }

  std::vector<signed char> flip(n, -1);  // -1: not reached yet
  std::vector<int> component, queue;
  int reoriented = 0;
  for (int seed = 0; seed < n; ++seed) {
    if (flip[seed] >= 0) continue;
    // Breadth-first from the seed: a neighbour whose shared edge runs the same direction
    // must have the opposite flip state.
    component.clear();
    queue.assign(1, seed);
    flip[seed] = 0;
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const int f = queue[head];
      component.push_back(f);
      for (int l = offsets[f]; l < offsets[f + 1]; ++l) {
        const Adjacency& a = adjacent[links[l]];
        const int g = a.f0 == f ? a.f1 : a.f0;
        const signed char want = static_cast<signed char>(flip[f] ^ (a.same_direction ? 1 : 0));
        if (flip[g] < 0) {
          flip[g] = want;
          queue.push_back(g);
        } else if (flip[g] != want) {
          fail(w.path, fmt::format("the mesh is not orientable (like a Möbius strip): the faces on either side of "
                                   "edge ({}, {}) cannot be given matching orientations",
                                   a.lo + w.base, a.hi + w.base));
        }
      }
    }
    // Keep the orientation most of the component already has.
    const int flipped = static_cast<int>(std::count_if(component.begin(), component.end(), [&](int f) { return flip[f] == 1; }));
    const bool invert = 2 * flipped > static_cast<int>(component.size());
    for (int f : component) {
      if ((flip[f] == 1) != invert) {
        std::swap(w.tris[f][1], w.tris[f][2]);
        std::swap(w.tri_corners[f][1], w.tri_corners[f][2]);
        ++reoriented;
      }
    }
  }
  if (reoriented > 0) w.repairs.push_back(fmt::format("reoriented {}", count_of(reoriented, "face", "faces")));
}

// ---- h. unreferenced vertices ---------------------------------------------------------

void remove_unreferenced(Work& w) {
  const int n = static_cast<int>(w.points.size());
  std::vector<int> new_index(n, -1);
  for (const Tri& t : w.tris)
    for (int v : t) new_index[v] = 0;
  int kept = 0;
  for (int v = 0; v < n; ++v) {
    if (new_index[v] < 0) continue;
    w.points[kept] = w.points[v];  // kept <= v: in place, relative order preserved
    w.point_source[kept] = w.point_source[v];
    new_index[v] = kept++;
  }
  if (kept == n) return;
  w.points.resize(kept);
  w.point_source.resize(kept);
  for (Tri& t : w.tris)
    for (int& v : t) v = new_index[v];
  w.renumbered = true;
  w.repairs.push_back(fmt::format("removed {}", count_of(n - kept, "unreferenced vertex", "unreferenced vertices")));
}

Mesh to_mesh(const Work& w) {
  Mesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(w.points.size()), 3);
  for (std::size_t v = 0; v < w.points.size(); ++v)
    for (int k = 0; k < 3; ++k) mesh.V(static_cast<Eigen::Index>(v), k) = w.points[v][k];
  mesh.F.resize(static_cast<Eigen::Index>(w.tris.size()), 3);
  for (std::size_t f = 0; f < w.tris.size(); ++f)
    for (int k = 0; k < 3; ++k) mesh.F(static_cast<Eigen::Index>(f), k) = w.tris[f][k];
  return mesh;
}

}  // namespace

Mesh soup_to_mesh(PolygonSoup soup, const std::string& path, int vertex_base, ReadReport* report,
                  SourceMap* sources) {
  Work w{path, vertex_base, {}, {}, {}, false, {}, {}, {}};
  if (soup.num_polygons() == 0 || soup.points.empty()) no_faces(w);

  if (soup.from_stl) {
    weld_stl_corners(soup, w);
  } else {
    w.points = std::move(soup.points);
  }
  w.point_source.resize(w.points.size());
  std::iota(w.point_source.begin(), w.point_source.end(), 0);
  triangulate(soup, w);
  // Corners are numbered 3f + k in int: keep that in range (only absurd polygons get here).
  if (w.tris.size() > static_cast<std::size_t>(INT_MAX / 3)) fail(path, "too many triangles for mrfmesh");
  remove_repeated_corners(w);
  const std::size_t note_position = w.repairs.size();  // the zero-area note belongs here
  remove_duplicate_faces(w);
  if (const auto note = zero_area_note(w)) w.repairs.insert(w.repairs.begin() + static_cast<std::ptrdiff_t>(note_position), *note);
  if (w.tris.empty()) no_faces(w, " left after removing the faces with a repeated vertex");

  const std::vector<Adjacency> adjacent = edge_adjacency(w);
  const Split split = split_nonmanifold_vertices(w, adjacent);
  const std::size_t split_position = w.repairs.size();
  orient(w, adjacent);
  remove_unreferenced(w);
  if (split.copies > 0)
    w.repairs.insert(w.repairs.begin() + static_cast<std::ptrdiff_t>(split_position), describe_split(split, w));

  if (report) {
    report->repairs.insert(report->repairs.end(), w.repairs.begin(), w.repairs.end());
    report->vertices_renumbered = report->vertices_renumbered || w.renumbered;
  }
  if (sources) {
    sources->vertex = std::move(w.point_source);
    sources->face = std::move(w.tri_source);
    sources->corner.clear();
    sources->corner.reserve(3 * w.tri_corners.size());
    for (const Tri& t : w.tri_corners) sources->corner.insert(sources->corner.end(), t.begin(), t.end());
  }
  return to_mesh(w);
}

}  // namespace mrfmesh::io
