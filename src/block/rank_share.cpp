// A rank's share of a binary PLY, gathered with each rank reading 1/P of it (rank_share.h).
#include "block/rank_share.h"

#include <algorithm>
#include <string>

#include "mrfmesh/errors.h"

namespace mrfmesh::block {

Eigen::Index RankShare::find(int v) const {
  const auto it = std::lower_bound(vertex_ids.begin(), vertex_ids.end(), v);
  return it != vertex_ids.end() && *it == v ? it - vertex_ids.begin() : -1;
}

namespace {

// The rank that read vertex v (row_share's inverse).
int reader_of(int v, long long n, int ranks) {
  int q = static_cast<int>(static_cast<long long>(v) * ranks / std::max(1LL, n));
  while (q + 1 < ranks && row_share(n, q + 1, ranks).first <= v) ++q;
  while (q > 0 && row_share(n, q, ranks).first > v) --q;
  return q;
}

// A fault one rank met while reading, on every rank (comm.agree), with its type.
template <class Read>
void read_agreed(Communicator& comm, Read&& read) {
  std::string error;
  try {
    read();
  } catch (const NotRunnableFromFile& e) {
    error = std::string("N") + e.what();
  } catch (const InputError& e) {
    error = std::string("I") + e.what();
  }
  comm.agree(error);
  if (!error.empty() && error[0] == 'N') throw NotRunnableFromFile(error.substr(1));
  if (!error.empty()) throw InputError(error.substr(1));
}

void append_row(std::vector<double>& out, const Eigen::Ref<const Eigen::RowVector3d>& row) {
  out.insert(out.end(), {row(0), row(1), row(2)});
}

}  // namespace

RankShare gather_rank_share(const io::PlyLayout& layout, const CodeRanges& ranges, const CellGrid& grid, int reach,
                            Communicator& comm) {
  const int P = comm.size(), me = comm.rank();
  const long long n = layout.num_vertices, m = layout.num_faces;
  const CellGrid cells = grid.scaled((reach + 1.0) / reach * (1 + 1e-6));
  RankShare share;
  share.cell = cells.cell();
  share.reach = reach;

  // 1. This rank's positions: each to the rank of its block; the cells of every rank's own
  // vertices to all ranks (key halves as ints).
  const auto [vb, ve] = row_share(n, me, P);
  Positions read(ve - vb, 3);
  read_agreed(comm, [&] {
    io::for_each_ply_position_chunk(layout, [&](int first, const Positions& rows) { read.middleRows(first - vb, rows.rows()) = rows; },
                                    vb, ve);
  });
  std::vector<std::vector<int>> ids_out(P), ids_in, own_ids;
  std::vector<std::vector<double>> rows_out(P), rows_in, own_rows;
  std::vector<std::pair<std::uint64_t, int>> own_cells;  // (cell, rank)
  for (Eigen::Index i = 0; i < read.rows(); ++i) {
    const Vec3 p = read.row(i).transpose();
    const int d = rank_of_block(ranges.block_of(p), ranges.count(), P);
    ids_out[d].push_back(vb + static_cast<int>(i));
    append_row(rows_out[d], read.row(i));
    own_cells.push_back({cells.key(p), d});
  }
  comm.exchange(ids_out, own_ids);
  comm.exchange(rows_out, own_rows);
  ids_out.assign(P, {});
  rows_out.assign(P, {});
  std::sort(own_cells.begin(), own_cells.end());
  own_cells.erase(std::unique(own_cells.begin(), own_cells.end()), own_cells.end());
  {
    std::vector<int> packed;
    for (const auto& [key, d] : own_cells)
      packed.insert(packed.end(), {static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu), d});
    std::vector<std::vector<int>> out(P, packed), in;
    comm.exchange(out, in);
    own_cells.clear();
    for (const auto& list : in)
      for (size_t i = 0; i < list.size(); i += 3)
        own_cells.push_back({static_cast<std::uint64_t>(static_cast<std::uint32_t>(list[i])) << 32 |
                                 static_cast<std::uint32_t>(list[i + 1]),
                             list[i + 2]});
    std::sort(own_cells.begin(), own_cells.end());
    own_cells.erase(std::unique(own_cells.begin(), own_cells.end()), own_cells.end());
  }
  // The ranks whose widened own cells hold a cell (per distinct cell of this rank's rows).
  std::vector<std::pair<std::uint64_t, std::vector<int>>> near;  // sorted by cell
  {
    std::vector<std::uint64_t> keys;
    for (Eigen::Index i = 0; i < read.rows(); ++i) keys.push_back(cells.key(read.row(i).transpose()));
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    for (std::uint64_t key : keys) {
      std::vector<int> ranks;
      CellGrid::around(key, reach, [&](std::uint64_t c) {
        for (auto it = std::lower_bound(own_cells.begin(), own_cells.end(), std::pair<std::uint64_t, int>{c, 0});
             it != own_cells.end() && it->first == c; ++it)
          ranks.push_back(it->second);
      });
      std::sort(ranks.begin(), ranks.end());
      ranks.erase(std::unique(ranks.begin(), ranks.end()), ranks.end());
      near.push_back({key, std::move(ranks)});
    }
  }
  own_cells = {};

  // 2. This rank's faces; the corners' questions to the ranks that read them.
  const auto [fb, fe] = row_share(m, me, P);
  std::vector<int> corners;
  corners.reserve(3 * static_cast<size_t>(fe - fb));
  read_agreed(comm, [&] {
    io::for_each_ply_face_chunk(layout, [&](int, const int* c, int count) { corners.insert(corners.end(), c, c + 3 * count); }, 1 << 18,
                                fb, fe);
  });
  std::vector<int> asked = corners;
  std::sort(asked.begin(), asked.end());
  asked.erase(std::unique(asked.begin(), asked.end()), asked.end());
  for (int v : asked) ids_out[reader_of(v, n, P)].push_back(v);
  comm.exchange(ids_out, ids_in);

  // 3. The answers: for each asked vertex its row, and the ranks it is near ([count, ranks]).
  std::vector<std::vector<int>> near_out(P), near_in;
  for (int q = 0; q < P; ++q)
    for (int v : ids_in[q]) {
      const auto row = read.row(v - vb);
      const std::uint64_t key = cells.key(row.transpose());
      const auto& ranks = std::lower_bound(near.begin(), near.end(), key, [](const auto& e, std::uint64_t k) { return e.first < k; })->second;
      near_out[q].push_back(static_cast<int>(ranks.size()));
      near_out[q].insert(near_out[q].end(), ranks.begin(), ranks.end());
      append_row(rows_out[q], row);
    }
  comm.exchange(near_out, near_in);
  comm.exchange(rows_out, rows_in);
  read = Positions();
  near = {};
  // `asked` is increasing and the readers' ranges are in rank order, so the answers, taken in
  // rank order, are in the order of `asked`.
  std::vector<int> near_first{0}, near_ranks;
  Positions asked_rows(static_cast<Eigen::Index>(asked.size()), 3);
  {
    Eigen::Index a = 0;
    for (int q = 0; q < P; ++q) {
      size_t j = 0;
      for (size_t i = 0; i < ids_out[q].size(); ++i, ++a) {
        const int count = near_in[q][j++];
        near_ranks.insert(near_ranks.end(), near_in[q].begin() + static_cast<std::ptrdiff_t>(j),
                          near_in[q].begin() + static_cast<std::ptrdiff_t>(j + count));
        j += count;
        near_first.push_back(static_cast<int>(near_ranks.size()));
        asked_rows.row(a) = Eigen::RowVector3d(rows_in[q][3 * i], rows_in[q][3 * i + 1], rows_in[q][3 * i + 2]);
      }
    }
  }

  // 4. Each face, with its corners' rows, to the ranks one of its corners is near:
  // [#faces, (face, 3 corners) per face, the corners' ids] and their rows.
  std::vector<std::vector<int>> face_out(P), corner_out(P);
  {
    std::vector<int> to;
    for (int f = 0; f < fe - fb; ++f) {
      to.clear();
      for (int k = 0; k < 3; ++k) {
        const auto a = std::lower_bound(asked.begin(), asked.end(), corners[3 * f + k]) - asked.begin();
        to.insert(to.end(), near_ranks.begin() + near_first[a], near_ranks.begin() + near_first[a + 1]);
      }
      std::sort(to.begin(), to.end());
      to.erase(std::unique(to.begin(), to.end()), to.end());
      for (int d : to) {
        face_out[d].insert(face_out[d].end(), {fb + f, corners[3 * f], corners[3 * f + 1], corners[3 * f + 2]});
        corner_out[d].insert(corner_out[d].end(), corners.begin() + 3 * f, corners.begin() + 3 * f + 3);
      }
    }
  }
  corners = {};
  for (int d = 0; d < P; ++d) {
    std::vector<int>& c = corner_out[d];
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    rows_out[d].clear();
    for (int v : c) append_row(rows_out[d], asked_rows.row(std::lower_bound(asked.begin(), asked.end(), v) - asked.begin()));
    std::vector<int>& out = face_out[d];
    out.insert(out.begin(), static_cast<int>(out.size() / 4));
    out.insert(out.end(), c.begin(), c.end());
    c = {};
  }
  asked = {};
  asked_rows = Positions();
  std::vector<std::vector<int>> face_in;
  comm.exchange(face_out, face_in);
  face_out = {};
  std::vector<std::vector<double>> corner_rows_in;
  comm.exchange(rows_out, corner_rows_in);
  rows_out = {};

  // The share: the faces in order (the senders' ranges are in rank order), the vertices
  // (own ones and corners) sorted by id, each once (a vertex sent twice has one row).
  std::vector<std::pair<int, const double*>> vertices;  // (id, its row in what arrived)
  int faces = 0;
  for (int q = 0; q < P; ++q) {
    for (size_t i = 0; i < own_ids[q].size(); ++i) vertices.push_back({own_ids[q][i], &own_rows[q][3 * i]});
    const std::vector<int>& in = face_in[q];
    if (in.empty()) continue;
    faces += in[0];
    for (size_t i = 1 + 4 * static_cast<size_t>(in[0]), j = 0; i < in.size(); ++i, ++j)
      vertices.push_back({in[i], &corner_rows_in[q][3 * j]});
  }
  std::sort(vertices.begin(), vertices.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  vertices.erase(std::unique(vertices.begin(), vertices.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
                 vertices.end());
  share.vertex_ids.reserve(vertices.size());
  share.rows.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (size_t i = 0; i < vertices.size(); ++i) {
    share.vertex_ids.push_back(vertices[i].first);
    share.rows.row(static_cast<Eigen::Index>(i)) = Eigen::RowVector3d(vertices[i].second[0], vertices[i].second[1], vertices[i].second[2]);
  }
  share.face_ids.reserve(static_cast<size_t>(faces));
  share.faces.resize(faces, 3);
  for (int q = 0; q < P; ++q) {
    const std::vector<int>& in = face_in[q];
    for (int i = 0; !in.empty() && i < in[0]; ++i) {
      share.faces.row(static_cast<Eigen::Index>(share.face_ids.size())) = Eigen::RowVector3i(in[1 + 4 * i + 1], in[1 + 4 * i + 2], in[1 + 4 * i + 3]);
      share.face_ids.push_back(in[1 + 4 * i]);
    }
  }
  return share;
}

}  // namespace mrfmesh::block
