// A rank's share of a binary PLY, gathered with each rank reading 1/P of it (rank_share.h).
#include "block/rank_share.h"

#include <algorithm>
#include <numeric>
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

void append_row(std::vector<double>& out, const Eigen::Ref<const Eigen::RowVector3d>& row) {
  out.insert(out.end(), {row(0), row(1), row(2)});
}

}  // namespace

namespace {

// The rounds every rank takes part in: the most any rank needs for `count` items.
int rounds_for(long long count, int round, Communicator& comm) {
  std::vector<double> most{static_cast<double>((count + round - 1) / round)};
  comm.max(most);
  return static_cast<int>(most[0]);
}

// The vertices a rank receives (its own, its faces' corners), each kept once: a bit per
// vertex of the mesh says which it has.
struct Received {
  struct Entry {
    int id;
    double p[3];
  };
  std::vector<Entry> entries;
  std::vector<std::uint64_t> have;
  explicit Received(long long n) : have((static_cast<size_t>(n) + 63) / 64, 0) {}
  void add(int id, const double* p) {
    std::uint64_t& word = have[static_cast<size_t>(id) >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (id & 63);
    if (word & bit) return;
    word |= bit;
    entries.push_back({id, {p[0], p[1], p[2]}});
  }
};

}  // namespace

RankShare gather_rank_share(const io::PlyLayout& layout, const CodeRanges& ranges, const CellGrid& grid, int reach,
                            Communicator& comm, int round) {
  const int kRound = round;
  const int P = comm.size(), me = comm.rank();
  const long long n = layout.num_vertices, m = layout.num_faces;
  const CellGrid cells = grid.scaled((reach + 1.0) / reach * (1 + 1e-6));
  RankShare share;
  share.cell = cells.cell();
  share.reach = reach;
  Received got(n);

  // This rank's positions (kept until its last corner is answered) and faces. The faces are
  // read whole before any is sent, so that a fault is found in the order one process finds it.
  const auto [vb, ve] = row_share(n, me, P);
  const auto [fb, fe] = row_share(m, me, P);
  Positions read(ve - vb, 3);
  std::vector<int> corners;
  corners.reserve(3 * static_cast<size_t>(fe - fb));
  agreed(comm, [&] {
    io::for_each_ply_position_chunk(layout, [&](int first, const Positions& rows) { read.middleRows(first - vb, rows.rows()) = rows; },
                                    vb, ve);
    io::for_each_ply_face_chunk(layout, [&](int, const int* c, int count) { corners.insert(corners.end(), c, c + 3 * count); }, 1 << 18,
                                fb, fe);
  });

  // 1. Every vertex to the rank of its block, in rounds; the cells of every rank's own
  // vertices to all ranks (a cell's key as two ints, and its rank).
  std::vector<std::vector<int>> ids_out(P), ids_in;
  std::vector<std::vector<double>> rows_out(P), rows_in;
  std::vector<std::pair<std::uint64_t, int>> own_cells;  // (cell, rank)
  const auto dedupe = [](auto& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  };
  for (int k = 0, rounds = rounds_for(ve - vb, kRound, comm); k < rounds; ++k) {
    for (auto& list : ids_out) list.clear();
    for (auto& list : rows_out) list.clear();
    const Eigen::Index from = std::min<Eigen::Index>(read.rows(), Eigen::Index{k} * kRound),
                       to = std::min<Eigen::Index>(read.rows(), from + kRound);
    for (Eigen::Index i = from; i < to; ++i) {
      const Vec3 p = read.row(i).transpose();
      const int d = rank_of_block(ranges.block_of(p), ranges.count(), P);
      ids_out[d].push_back(vb + static_cast<int>(i));
      append_row(rows_out[d], read.row(i));
      own_cells.push_back({cells.key(p), d});
    }
    dedupe(own_cells);
    comm.exchange(ids_out, ids_in);
    comm.exchange(rows_out, rows_in);
    for (int q = 0; q < P; ++q)
      for (size_t i = 0; i < ids_in[q].size(); ++i) got.add(ids_in[q][i], &rows_in[q][3 * i]);
  }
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
    dedupe(own_cells);
  }
  // The ranks whose widened own cells hold a cell, for every distinct cell of this rank's rows.
  std::vector<std::pair<std::uint64_t, std::vector<int>>> near;  // sorted by cell
  {
    std::vector<std::uint64_t> keys;
    for (Eigen::Index i = 0; i < read.rows(); ++i) keys.push_back(cells.key(read.row(i).transpose()));
    dedupe(keys);
    for (std::uint64_t key : keys) {
      std::vector<int> ranks;
      CellGrid::around(key, reach, [&](std::uint64_t c) {
        for (auto it = std::lower_bound(own_cells.begin(), own_cells.end(), std::pair<std::uint64_t, int>{c, 0});
             it != own_cells.end() && it->first == c; ++it)
          ranks.push_back(it->second);
      });
      dedupe(ranks);
      near.push_back({key, std::move(ranks)});
    }
  }
  own_cells = {};
  const auto near_ranks_of = [&](const Eigen::Ref<const Eigen::RowVector3d>& row) -> const std::vector<int>& {
    const std::uint64_t key = cells.key(row.transpose());
    return std::lower_bound(near.begin(), near.end(), key, [](const auto& e, std::uint64_t k) { return e.first < k; })->second;
  };

  // 2.-4. The faces, in rounds: the corners' questions to the ranks that read them, their
  // answers (the ranks a corner is near, [count, ranks...], and its row), then each face with
  // its corners' rows to every rank one of its corners is near: [#faces, (face, 3 corners)
  // per face, the corners' ids], and their rows.
  std::vector<int> face_ids;
  std::vector<int> face_corners;
  std::vector<std::vector<int>> near_out(P), near_in, corner_out(P);
  for (int k = 0, rounds = rounds_for(fe - fb, kRound, comm); k < rounds; ++k) {
    const int from = std::min(fe - fb, k * kRound), to = std::min(fe - fb, from + kRound);
    std::vector<int> asked(corners.begin() + 3 * static_cast<std::ptrdiff_t>(from), corners.begin() + 3 * static_cast<std::ptrdiff_t>(to));
    dedupe(asked);
    for (auto& list : ids_out) list.clear();
    for (int v : asked) ids_out[reader_of(v, n, P)].push_back(v);
    comm.exchange(ids_out, ids_in);
    for (int q = 0; q < P; ++q) {
      near_out[q].clear();
      rows_out[q].clear();
      for (int v : ids_in[q]) {
        const auto row = read.row(v - vb);
        const std::vector<int>& ranks = near_ranks_of(row);
        near_out[q].push_back(static_cast<int>(ranks.size()));
        near_out[q].insert(near_out[q].end(), ranks.begin(), ranks.end());
        append_row(rows_out[q], row);
      }
    }
    comm.exchange(near_out, near_in);
    comm.exchange(rows_out, rows_in);
    // `asked` is increasing and the readers' ranges are in rank order, so the answers, taken
    // in rank order, are in the order of `asked`.
    std::vector<int> first{0}, ranks;
    std::vector<double> asked_rows;
    for (int q = 0; q < P; ++q)
      for (size_t i = 0, j = 0; i < ids_out[q].size(); ++i) {
        const int count = near_in[q][j++];
        ranks.insert(ranks.end(), near_in[q].begin() + static_cast<std::ptrdiff_t>(j), near_in[q].begin() + static_cast<std::ptrdiff_t>(j + count));
        j += count;
        first.push_back(static_cast<int>(ranks.size()));
        asked_rows.insert(asked_rows.end(), rows_in[q].begin() + static_cast<std::ptrdiff_t>(3 * i),
                          rows_in[q].begin() + static_cast<std::ptrdiff_t>(3 * i + 3));
      }
    const auto index_of = [&](int v) { return std::lower_bound(asked.begin(), asked.end(), v) - asked.begin(); };
    std::vector<std::vector<int>>& face_out = near_out;  // reused
    for (int d = 0; d < P; ++d) {
      face_out[d].assign(1, 0);
      corner_out[d].clear();
    }
    std::vector<int> to_ranks;
    for (int f = from; f < to; ++f) {
      const int* c = &corners[3 * static_cast<size_t>(f)];
      to_ranks.clear();
      for (int i = 0; i < 3; ++i) {
        const auto a = index_of(c[i]);
        to_ranks.insert(to_ranks.end(), ranks.begin() + first[a], ranks.begin() + first[a + 1]);
      }
      dedupe(to_ranks);
      for (int d : to_ranks) {
        ++face_out[d][0];
        face_out[d].insert(face_out[d].end(), {fb + f, c[0], c[1], c[2]});
        corner_out[d].insert(corner_out[d].end(), c, c + 3);
      }
    }
    for (int d = 0; d < P; ++d) {
      dedupe(corner_out[d]);
      rows_out[d].clear();
      for (int v : corner_out[d]) {
        const double* p = &asked_rows[3 * static_cast<size_t>(index_of(v))];
        rows_out[d].insert(rows_out[d].end(), p, p + 3);
      }
      face_out[d].insert(face_out[d].end(), corner_out[d].begin(), corner_out[d].end());
    }
    comm.exchange(face_out, ids_in);
    comm.exchange(rows_out, rows_in);
    // The faces of this round arrive in rank order, each sender's in file order; a round's
    // faces all follow the last round's only within one sender, so they are sorted at the end.
    for (int q = 0; q < P; ++q) {
      const std::vector<int>& in = ids_in[q];
      const size_t faces = static_cast<size_t>(in[0]);
      for (size_t i = 0; i < faces; ++i) {
        face_ids.push_back(in[1 + 4 * i]);
        face_corners.insert(face_corners.end(), in.begin() + static_cast<std::ptrdiff_t>(2 + 4 * i),
                            in.begin() + static_cast<std::ptrdiff_t>(5 + 4 * i));
      }
      for (size_t i = 1 + 4 * faces, j = 0; i < in.size(); ++i, ++j) got.add(in[i], &rows_in[q][3 * j]);
    }
  }
  read = Positions();
  corners = {};
  near = {};
  got.have = {};

  // The share: the vertices and the faces sorted by id.
  std::sort(got.entries.begin(), got.entries.end(), [](const Received::Entry& a, const Received::Entry& b) { return a.id < b.id; });
  share.vertex_ids.reserve(got.entries.size());
  share.rows.resize(static_cast<Eigen::Index>(got.entries.size()), 3);
  for (size_t i = 0; i < got.entries.size(); ++i) {
    share.vertex_ids.push_back(got.entries[i].id);
    share.rows.row(static_cast<Eigen::Index>(i)) = Eigen::RowVector3d(got.entries[i].p[0], got.entries[i].p[1], got.entries[i].p[2]);
  }
  got.entries = {};
  std::vector<int> order(face_ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return face_ids[a] < face_ids[b]; });
  share.face_ids.reserve(face_ids.size());
  share.faces.resize(static_cast<Eigen::Index>(face_ids.size()), 3);
  for (size_t i = 0; i < order.size(); ++i) {
    share.face_ids.push_back(face_ids[order[i]]);
    share.faces.row(static_cast<Eigen::Index>(i)) =
        Eigen::RowVector3i(face_corners[3 * order[i]], face_corners[3 * order[i] + 1], face_corners[3 * order[i] + 2]);
  }
  return share;
}

}  // namespace mrfmesh::block
