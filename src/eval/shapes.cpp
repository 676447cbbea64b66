// Synthetic models of the thesis with known ridges (Figs. 7.1, 7.13, 9.3, 11.8).
#include "mrfmesh/geometry.h"
#include "mrfmesh/shapes.h"

#include <cmath>
#include <map>
#include <numbers>

#include "mrfmesh/errors.h"

namespace mrfmesh {
namespace {


void add_ridge_edge(Shape& s, int a, int b, int line) {
  s.ridge_edges.push_back({std::min(a, b), std::max(a, b)});
  s.ridge_line.push_back(line);
}

// A regular grid of (cols+1) x (rows+1) vertices placed by `position(i, j)`; cell (i, j)
// is split along the diagonal chosen by `rising(i, j)`: (i,j)-(i+1,j+1) when true, else
// (i+1,j)-(i,j+1). Triangles are counter-clockwise in the (i, j) parameter plane.
template <class Position, class Rising>
Mesh make_grid(int cols, int rows, Position&& position, Rising&& rising) {
  Mesh m;
  m.V.resize((cols + 1) * (rows + 1), 3);
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= cols; ++i) m.V.row(j * (cols + 1) + i) = position(i, j).transpose();
  m.F.resize(2 * cols * rows, 3);
  int f = 0;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const int p00 = j * (cols + 1) + i, p10 = p00 + 1, p01 = p00 + cols + 1, p11 = p01 + 1;
      if (rising(i, j)) {
        m.F.row(f++) << p00, p10, p11;
        m.F.row(f++) << p00, p11, p01;
      } else {
        m.F.row(f++) << p00, p10, p01;
        m.F.row(f++) << p10, p11, p01;
      }
    }
  return m;
}

int grid_index(int cols, int i, int j) { return j * (cols + 1) + i; }

}  // namespace

Shape make_cube(int n) {
  if (n < 1) throw UsageError("cube size n must be at least 1");
  Shape s;
  std::map<std::array<int, 3>, int> index;  // lattice point -> vertex
  std::vector<Vec3> points;
  auto vertex = [&](std::array<int, 3> p) {
    auto [it, added] = index.try_emplace(p, static_cast<int>(points.size()));
    if (added) points.emplace_back(p[0] - n / 2.0, p[1] - n / 2.0, p[2] - n / 2.0);
    return it->second;
  };
  std::vector<std::array<int, 3>> faces;
  for (int axis = 0; axis < 3; ++axis)
    for (int side : {0, n}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // e_u x e_v = e_axis
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          auto at = [&](int da, int db) {
            std::array<int, 3> p{};
            p[axis] = side, p[u] = a + da, p[v] = b + db;
            return vertex(p);
          };
          const int p00 = at(0, 0), p10 = at(1, 0), p11 = at(1, 1), p01 = at(0, 1);
          if (side == n) {  // outward normal +e_axis: counter-clockwise in (u, v)
            faces.push_back({p00, p10, p11});
            faces.push_back({p00, p11, p01});
          } else {
            faces.push_back({p00, p11, p10});
            faces.push_back({p00, p01, p11});
          }
        }
    }
  s.mesh.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) s.mesh.V.row(static_cast<Eigen::Index>(i)) = points[i].transpose();
  s.mesh.F.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f)
    s.mesh.F.row(static_cast<Eigen::Index>(f)) << faces[f][0], faces[f][1], faces[f][2];
  // Ridges: unit segments along the 12 cube edges, i.e. two coordinates at an extreme.
  s.line_angle_deg.assign(12, 90.0);
  int line = 0;
  for (int axis = 0; axis < 3; ++axis)
    for (int s1 : {0, n})
      for (int s2 : {0, n}) {
        for (int t = 0; t < n; ++t) {
          std::array<int, 3> p{}, q{};
          p[axis] = t, q[axis] = t + 1;
          p[(axis + 1) % 3] = q[(axis + 1) % 3] = s1;
          p[(axis + 2) % 3] = q[(axis + 2) % 3] = s2;
          add_ridge_edge(s, index.at(p), index.at(q), line);
        }
        ++line;
      }
  return s;
}

Shape make_ridge(double angle_deg, int half_width, int length) {
  if (!(angle_deg >= 0 && angle_deg < 180)) throw UsageError("ridge angle must be in [0, 180) degrees");
  if (half_width < 1 || length < 1) throw UsageError("ridge model needs at least one cell per side");
  Shape s;
  const double half = 0.5 * angle_deg * kDeg;  // each strip tilts by phi/2
  const int cols = 2 * half_width;
  s.mesh = make_grid(
      cols, length,
      [&](int i, int j) {
        const int c = i - half_width;  // signed distance from the ridge in cells
        return Vec3(c * std::cos(half), j, -std::abs(c) * std::sin(half));
      },
      // Mirror the diagonals about the ridge so that the model is symmetric.
      [&](int i, int) { return i >= half_width; });
  for (int j = 0; j < length; ++j)
    add_ridge_edge(s, grid_index(cols, half_width, j), grid_index(cols, half_width, j + 1), 0);
  s.line_angle_deg = {angle_deg};
  return s;
}

Shape make_edgy() {
  Shape s;
  constexpr int kPanels = 10, kPanelCells = 6, kLength = 12;
  // Profile in the (x, z) plane: turn by +68, -73, +78, ... so the strip climbs as a
  // staircase and never folds back onto itself.
  std::vector<double> px{0}, pz{0};
  double heading = 0;
  for (int p = 0; p < kPanels; ++p) {
    if (p > 0) {
      const double turn = 68.0 + 5.0 * (p - 1);
      s.line_angle_deg.push_back(turn);
      heading += (p % 2 == 1 ? 1 : -1) * turn * kDeg;
    }
    for (int c = 0; c < kPanelCells; ++c) {
      px.push_back(px.back() + std::cos(heading));
      pz.push_back(pz.back() + std::sin(heading));
    }
  }
  const int cols = kPanels * kPanelCells;
  s.mesh = make_grid(
      cols, kLength, [&](int i, int j) { return Vec3(px[i], j, pz[i]); },
      [](int i, int j) { return (i + j) % 2 == 0; });
  for (int r = 1; r < kPanels; ++r)
    for (int j = 0; j < kLength; ++j)
      add_ridge_edge(s, grid_index(cols, r * kPanelCells, j), grid_index(cols, r * kPanelCells, j + 1), r - 1);
  return s;
}

Shape make_zigzag(double straight_deg, double zigzag_deg) {
  if (!(straight_deg > 0 && straight_deg < 180 && zigzag_deg > 0 && zigzag_deg < 180))
    throw UsageError("zigzag model angles must be in (0, 180) degrees");
  Shape s;
  constexpr int kCols = 12, kRows = 10, kStraightRow = 3, kZigRow = 6;
  // Zigzag path: (i, kZigRow + i % 2), following cell diagonals, turning 90 degrees at each
  // vertex. Straight path: row kStraightRow. Path vertices are lifted; everything else is
  // flat, so each path edge is a crease between two slopes ("fence").
  // Straight: the foot of each slope is 1 cell away -> phi = 2 atan(h).
  // Zigzag: the foot is 1/sqrt(2) away from a diagonal -> phi = 2 atan(h sqrt(2)).
  const double h_straight = std::tan(0.5 * straight_deg * kDeg);
  const double h_zig = std::tan(0.5 * zigzag_deg * kDeg) / std::sqrt(2.0);
  auto on_zigzag = [&](int i, int j) { return j == kZigRow + i % 2; };
  s.mesh = make_grid(
      kCols, kRows,
      [&](int i, int j) {
        const double z = j == kStraightRow ? h_straight : on_zigzag(i, j) ? h_zig : 0.0;
        return Vec3(i, j, z);
      },
      // In the zigzag band the diagonal must follow the path: rising where i is even.
      [&](int i, int j) { return j == kZigRow ? i % 2 == 0 : (i + j) % 2 == 0; });
  for (int i = 0; i < kCols; ++i) {
    add_ridge_edge(s, grid_index(kCols, i, kStraightRow), grid_index(kCols, i + 1, kStraightRow), 0);
    add_ridge_edge(s, grid_index(kCols, i, kZigRow + i % 2), grid_index(kCols, i + 1, kZigRow + (i + 1) % 2), 1);
  }
  s.line_angle_deg = {straight_deg, zigzag_deg};
  return s;
}

Shape make_sphere(int levels, double radius) {
  if (levels < 0 || levels > 8) throw UsageError("sphere subdivision levels must be in [0, 8]");
  const double g = (1 + std::sqrt(5.0)) / 2;  // golden ratio: icosahedron corners
  std::vector<Vec3> p = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                         {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoint;
    auto mid = [&](int a, int b) {
      auto [it, added] = midpoint.try_emplace({std::min(a, b), std::max(a, b)}, static_cast<int>(p.size()));
      if (added) p.push_back((p[a] + p[b]) / 2);
      return it->second;
    };
    std::vector<std::array<int, 3>> finer;
    for (const auto& [a, b, c] : f) {
      const int ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      finer.insert(finer.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
    }
    f.swap(finer);
  }
  Shape s;
  s.mesh.V.resize(static_cast<Eigen::Index>(p.size()), 3);
  for (size_t i = 0; i < p.size(); ++i) s.mesh.V.row(static_cast<Eigen::Index>(i)) = radius * p[i].normalized().transpose();
  s.mesh.F.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) s.mesh.F.row(static_cast<Eigen::Index>(i)) << f[i][0], f[i][1], f[i][2];
  return s;
}

Shape make_shape(const std::string& name, int n, double angle_deg) {
  if (name == "cube") return make_cube(n);
  if (name == "ridge") return make_ridge(angle_deg);
  if (name == "edgy") return make_edgy();
  if (name == "zigzag") return make_zigzag();
  if (name == "sphere") return make_sphere();
  throw UsageError("unknown model '" + name + "' (use cube, ridge, edgy, zigzag or sphere)");
}

}  // namespace mrfmesh
