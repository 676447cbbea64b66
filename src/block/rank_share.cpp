// A rank's share of a binary PLY, gathered with each rank reading 1/P of it (rank_share.h).
#include "block/rank_share.h"

#include <algorithm>
#include <numeric>
#include <string>
#include <tuple>

#include "mrfmesh/errors.h"
#include "util/sorted.h"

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

// The rounds every rank takes part in: the most any rank needs for `count` items.
int rounds_for(long long count, int round, Communicator& comm) {
  std::vector<double> most{static_cast<double>((count + round - 1) / round)};
  comm.max(most);
  return static_cast<int>(most[0]);
}

// One rank's part of gather_rank_share: what it read, what it received, and the four steps.
class Gathering {
 public:
  Gathering(const io::PlyLayout& layout, const CodeRanges& ranges, const CellGrid& grid, int reach, Communicator& comm,
            int round)
      : layout_(layout), ranges_(ranges), cells_(grid.scaled((reach + 1.0) / reach * (1 + 1e-6))), reach_(reach), comm_(comm),
        round_(round), P_(comm.size()), n_(layout.num_vertices), have_((static_cast<size_t>(n_) + 63) / 64, 0), ids_out_(P_),
        rows_out_(P_) {
    std::tie(vb_, ve_) = row_share(n_, comm.rank(), P_);
    std::tie(fb_, fe_) = row_share(layout.num_faces, comm.rank(), P_);
  }

  // This rank's positions (kept until its last corner is answered) and faces. The faces are
  // read whole before any is sent, so that a fault is found in the order one process finds it.
  void read() {
    read_.resize(ve_ - vb_, 3);
    corners_.reserve(3 * static_cast<size_t>(fe_ - fb_));
    agreed(comm_, [&] {
      io::for_each_ply_position_chunk(layout_, [&](int first, const Positions& rows) { read_.middleRows(first - vb_, rows.rows()) = rows; },
                                      vb_, ve_);
      io::for_each_ply_face_chunk(layout_, [&](int, const int* c, int count) { corners_.insert(corners_.end(), c, c + 3 * count); },
                                  1 << 18, fb_, fe_);
    });
  }

  // 1. Every vertex to the rank of its block, in rounds, noting the cells of each rank's own
  // vertices; then those cells to all ranks, and for each cell of this rank's rows the ranks
  // whose own cells, widened by reach, hold it.
  void send_own_vertices() {
    std::vector<std::pair<std::uint64_t, int>> own_cells;  // (cell, rank)
    for (int k = 0, rounds = rounds_for(ve_ - vb_, round_, comm_); k < rounds; ++k) {
      clear(ids_out_);
      clear(rows_out_);
      const Eigen::Index from = std::min<Eigen::Index>(read_.rows(), Eigen::Index{k} * round_),
                         to = std::min<Eigen::Index>(read_.rows(), from + round_);
      for (Eigen::Index i = from; i < to; ++i) {
        const Vec3 p = read_.row(i).transpose();
        const int d = rank_of_block(ranges_.block_of(p), ranges_.count(), P_);
        ids_out_[d].push_back(vb_ + static_cast<int>(i));
        append_row(rows_out_[d], read_.row(i));
        own_cells.push_back({cells_.key(p), d});
      }
      util::sort_unique(own_cells);
      comm_.exchange(ids_out_, ids_in_);
      comm_.exchange(rows_out_, rows_in_);
      for (int q = 0; q < P_; ++q)
        for (size_t i = 0; i < ids_in_[q].size(); ++i) receive(ids_in_[q][i], &rows_in_[q][3 * i]);
    }
    find_near(share_cells(std::move(own_cells)));
  }

  // 2.-4. for faces [from, to) of this rank's share (one round).
  void send_faces(int from, int to) {
    const std::vector<int> asked = ask(from, to);
    answer();
    // `asked` is increasing and the readers' ranges are in rank order, so the answers, taken
    // in rank order, are in the order of `asked`: corner a is near ranks[first[a], first[a + 1]).
    std::vector<int> first{0}, ranks;
    std::vector<double> asked_rows;
    for (int q = 0; q < P_; ++q)
      for (size_t i = 0, j = 0; i < ids_out_[q].size(); ++i) {
        const int count = near_in_[q][j++];
        ranks.insert(ranks.end(), near_in_[q].begin() + static_cast<std::ptrdiff_t>(j), near_in_[q].begin() + static_cast<std::ptrdiff_t>(j + count));
        j += count;
        first.push_back(static_cast<int>(ranks.size()));
        asked_rows.insert(asked_rows.end(), rows_in_[q].begin() + static_cast<std::ptrdiff_t>(3 * i),
                          rows_in_[q].begin() + static_cast<std::ptrdiff_t>(3 * i + 3));
      }
    const auto index_of = [&](int v) { return std::lower_bound(asked.begin(), asked.end(), v) - asked.begin(); };
    // 4. To each rank: [#faces, (face, 3 corners) per face, the corners' ids], and their rows.
    std::vector<std::vector<int>> corners_out(P_);
    std::vector<std::vector<int>>& faces_out = ids_out_;
    for (auto& list : faces_out) list.assign(1, 0);
    std::vector<int> to_ranks;
    for (int f = from; f < to; ++f) {
      const int* c = &corners_[3 * static_cast<size_t>(f)];
      to_ranks.clear();
      for (int i = 0; i < 3; ++i) {
        const auto a = index_of(c[i]);
        to_ranks.insert(to_ranks.end(), ranks.begin() + first[a], ranks.begin() + first[a + 1]);
      }
      util::sort_unique(to_ranks);
      for (int d : to_ranks) {
        ++faces_out[d][0];
        faces_out[d].insert(faces_out[d].end(), {fb_ + f, c[0], c[1], c[2]});
        corners_out[d].insert(corners_out[d].end(), c, c + 3);
      }
    }
    for (int d = 0; d < P_; ++d) {
      util::sort_unique(corners_out[d]);
      rows_out_[d].clear();
      for (int v : corners_out[d]) {
        const double* p = &asked_rows[3 * static_cast<size_t>(index_of(v))];
        rows_out_[d].insert(rows_out_[d].end(), p, p + 3);
      }
      faces_out[d].insert(faces_out[d].end(), corners_out[d].begin(), corners_out[d].end());
    }
    comm_.exchange(faces_out, ids_in_);
    comm_.exchange(rows_out_, rows_in_);
    for (int q = 0; q < P_; ++q) {
      const std::vector<int>& in = ids_in_[q];
      const size_t faces = static_cast<size_t>(in[0]);
      for (size_t i = 0; i < faces; ++i) {
        face_ids_.push_back(in[1 + 4 * i]);
        face_corners_.insert(face_corners_.end(), in.begin() + static_cast<std::ptrdiff_t>(2 + 4 * i),
                             in.begin() + static_cast<std::ptrdiff_t>(5 + 4 * i));
      }
      for (size_t i = 1 + 4 * faces, j = 0; i < in.size(); ++i, ++j) receive(in[i], &rows_in_[q][3 * j]);
    }
  }

  void send_faces() {
    const int faces = fe_ - fb_;
    for (int k = 0, rounds = rounds_for(faces, round_, comm_); k < rounds; ++k) {
      const int from = static_cast<int>(std::min<long long>(faces, static_cast<long long>(k) * round_));
      send_faces(from, static_cast<int>(std::min<long long>(faces, static_cast<long long>(from) + round_)));
    }
  }

  // The share: the vertices and the faces sorted by id (a round's faces follow the last
  // round's only within one sender).
  RankShare take() {
    read_ = Positions();
    corners_ = {};
    near_ = {};
    have_ = {};
    RankShare share;
    share.cell = cells_.cell();
    share.reach = reach_;
    std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.id < b.id; });
    share.vertex_ids.reserve(entries_.size());
    share.rows.resize(static_cast<Eigen::Index>(entries_.size()), 3);
    for (size_t i = 0; i < entries_.size(); ++i) {
      share.vertex_ids.push_back(entries_[i].id);
      share.rows.row(static_cast<Eigen::Index>(i)) = Eigen::RowVector3d(entries_[i].p[0], entries_[i].p[1], entries_[i].p[2]);
    }
    entries_ = {};
    std::vector<int> order(face_ids_.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return face_ids_[a] < face_ids_[b]; });
    share.face_ids.reserve(face_ids_.size());
    share.faces.resize(static_cast<Eigen::Index>(face_ids_.size()), 3);
    for (size_t i = 0; i < order.size(); ++i) {
      share.face_ids.push_back(face_ids_[order[i]]);
      const int* c = &face_corners_[3 * static_cast<size_t>(order[i])];
      share.faces.row(static_cast<Eigen::Index>(i)) = Eigen::RowVector3i(c[0], c[1], c[2]);
    }
    return share;
  }

 private:
  struct Entry {
    int id;
    double p[3];
  };

  template <class T>
  static void clear(std::vector<std::vector<T>>& lists) {
    for (auto& list : lists) list.clear();
  }

  // A vertex received (its own, a face's corner), kept once: a bit per vertex of the mesh
  // says which this rank has.
  void receive(int id, const double* p) {
    std::uint64_t& word = have_[static_cast<size_t>(id) >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (id & 63);
    if (word & bit) return;
    word |= bit;
    entries_.push_back({id, {p[0], p[1], p[2]}});
  }

  // Every rank's (cell, rank) pairs to all ranks (a cell's key as two ints), merged.
  std::vector<std::pair<std::uint64_t, int>> share_cells(std::vector<std::pair<std::uint64_t, int>> own_cells) {
    std::vector<int> packed;
    for (const auto& [key, d] : own_cells)
      packed.insert(packed.end(), {static_cast<int>(key >> 32), static_cast<int>(key & 0xffffffffu), d});
    own_cells = {};
    std::vector<std::vector<int>> out(P_, packed), in;
    packed = {};
    comm_.exchange(out, in);
    std::vector<std::pair<std::uint64_t, int>> all;
    for (const auto& list : in)
      for (size_t i = 0; i < list.size(); i += 3)
        all.push_back({static_cast<std::uint64_t>(static_cast<std::uint32_t>(list[i])) << 32 | static_cast<std::uint32_t>(list[i + 1]),
                       list[i + 2]});
    util::sort_unique(all);
    return all;
  }

  // For every distinct cell of this rank's rows, the ranks one of whose own cells lies within
  // reach cells of it.
  void find_near(const std::vector<std::pair<std::uint64_t, int>>& own_cells) {
    std::vector<std::uint64_t> keys;
    for (Eigen::Index i = 0; i < read_.rows(); ++i) keys.push_back(cells_.key(read_.row(i).transpose()));
    util::sort_unique(keys);
    for (std::uint64_t key : keys) {
      std::vector<int> ranks;
      CellGrid::around(key, reach_, [&](std::uint64_t c) {
        for (auto it = std::lower_bound(own_cells.begin(), own_cells.end(), std::pair<std::uint64_t, int>{c, 0});
             it != own_cells.end() && it->first == c; ++it)
          ranks.push_back(it->second);
      });
      util::sort_unique(ranks);
      near_.push_back({key, std::move(ranks)});
    }
  }

  // 2. The distinct corners of faces [from, to), each asked of the rank that read it
  // (ids_out_[q]: the questions to rank q, increasing).
  std::vector<int> ask(int from, int to) {
    std::vector<int> asked(corners_.begin() + 3 * static_cast<std::ptrdiff_t>(from), corners_.begin() + 3 * static_cast<std::ptrdiff_t>(to));
    util::sort_unique(asked);
    clear(ids_out_);
    for (int v : asked) ids_out_[reader_of(v, n_, P_)].push_back(v);
    comm_.exchange(ids_out_, ids_in_);
    return asked;
  }

  // 3. For each question, the ranks the vertex is near ([count, ranks...]) and its row.
  void answer() {
    std::vector<std::vector<int>> near_out(P_);
    for (int q = 0; q < P_; ++q) {
      rows_out_[q].clear();
      for (int v : ids_in_[q]) {
        const auto row = read_.row(v - vb_);
        const std::uint64_t key = cells_.key(row.transpose());
        const std::vector<int>& ranks =
            std::lower_bound(near_.begin(), near_.end(), key, [](const auto& e, std::uint64_t k) { return e.first < k; })->second;
        near_out[q].push_back(static_cast<int>(ranks.size()));
        near_out[q].insert(near_out[q].end(), ranks.begin(), ranks.end());
        append_row(rows_out_[q], row);
      }
    }
    comm_.exchange(near_out, near_in_);
    comm_.exchange(rows_out_, rows_in_);
  }

  const io::PlyLayout& layout_;
  const CodeRanges& ranges_;
  const CellGrid cells_;
  const int reach_;
  Communicator& comm_;
  const int round_, P_;
  const long long n_;
  int vb_ = 0, ve_ = 0, fb_ = 0, fe_ = 0;  // this rank's rows and faces (row_share)
  Positions read_;
  std::vector<int> corners_;                                       // of this rank's faces
  std::vector<std::pair<std::uint64_t, std::vector<int>>> near_;  // sorted by cell
  std::vector<std::uint64_t> have_;
  std::vector<Entry> entries_;
  std::vector<int> face_ids_, face_corners_;
  std::vector<std::vector<int>> ids_out_, ids_in_, near_in_;
  std::vector<std::vector<double>> rows_out_, rows_in_;
};

}  // namespace

RankShare gather_rank_share(const io::PlyLayout& layout, const CodeRanges& ranges, const CellGrid& grid, int reach,
                            Communicator& comm, int round) {
  Gathering g(layout, ranges, grid, reach, comm, round);
  g.read();
  g.send_own_vertices();
  g.send_faces();
  return g.take();
}

}  // namespace mrfmesh::block
