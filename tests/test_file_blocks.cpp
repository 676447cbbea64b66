// Runs from the file (issue 16): a binary PLY read by offsets gives read_mesh's mesh; a block
// cut out of the file equals extract_block's on the whole mesh, also when the first region is
// too small and must be widened; denoise_file_in_blocks writes the bytes write_mesh writes of
// the in-core result; and a file it cannot run from is refused with NotRunnableFromFile.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "block/blocks.h"
#include "block/file_blocks.h"
#include "block/partition.h"
#include "block/rank_share.h"
#include "io/ply_stream.h"
#include "mrfmesh/blocked.h"
#include "mrfmesh/denoise.h"
#include "mrfmesh/errors.h"
#include "mrfmesh/io.h"
#include "mrfmesh/noise.h"
#include "mrfmesh/shapes.h"
#include "mrfmesh/topology.h"
#include "thread_ranks.h"

using namespace mrfmesh;

namespace {

std::string temp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "mrfmesh-test-file-blocks";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

bool same_bits(const Positions& a, const Positions& b) {
  return a.rows() == b.rows() && std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<size_t>(a.size())) == 0;
}

// A noisy cube (600 vertices a face side of 10) written as binary PLY.
Mesh noisy_cube(const std::string& path) {
  Mesh m = make_cube(10).mesh;
  m.V = add_gaussian_noise(m, 0.2, 7);
  write_mesh(path, m);
  return m;
}

// A block cut out of the file against extract_block's on the whole mesh, element for element.
void expect_same_block(const block::Block& want, const block::Block& got, const std::string& what) {
  EXPECT_EQ(want.vertex_ids, got.vertex_ids) << what;
  EXPECT_EQ(want.face_ids, got.face_ids) << what;
  EXPECT_TRUE(same_bits(want.mesh.V, got.mesh.V)) << what;
  EXPECT_EQ(want.mesh.F, got.mesh.F) << what;
  EXPECT_EQ(want.owned_vertices, got.owned_vertices) << what;
  EXPECT_EQ(want.owned_faces, got.owned_faces) << what;
  EXPECT_EQ(want.owned_edges, got.owned_edges) << what;
  EXPECT_EQ(want.vertex_blocks, got.vertex_blocks) << what;
}

}  // namespace

TEST(PlyStream, ReadsWhatReadMeshReads) {
  const std::string path = temp("cube.ply");
  const Mesh m = noisy_cube(path);
  const auto layout = io::streamable_ply(path);
  ASSERT_TRUE(layout);
  EXPECT_TRUE(same_bits(io::read_ply_positions(*layout), m.V));
  EXPECT_EQ(io::read_ply_triangles(*layout), m.F);
  io::write_ply_streamed(temp("copy.ply"), m.V, *layout);
  EXPECT_EQ(bytes_of(temp("copy.ply")), bytes_of(path));
}

TEST(PlyStream, ReadsRowsByTheirIds) {
  const std::string path = temp("cube_rows.ply");
  const Mesh m = noisy_cube(path);
  const auto layout = io::streamable_ply(path);
  ASSERT_TRUE(layout);
  const std::vector<int> ids{0, 1, 2, 77, 300, 301, m.num_vertices() - 1};
  const Positions rows = io::read_ply_rows(*layout, ids);
  ASSERT_EQ(rows.rows(), static_cast<Eigen::Index>(ids.size()));
  for (size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(rows.row(static_cast<Eigen::Index>(i)), m.V.row(ids[i])) << ids[i];
  int seen = 0;
  io::for_each_ply_position_chunk(*layout, [&](int first, const Positions& chunk) {
    EXPECT_EQ(first, 100);
    EXPECT_TRUE(same_bits(chunk, m.V.middleRows(100, 50)));
    seen += static_cast<int>(chunk.rows());
  }, 100, 150);
  EXPECT_EQ(seen, 50);
  EXPECT_THROW(io::read_ply_rows(*layout, {m.num_vertices()}), InputError);
}

// The blocks are code ranges of equal counts (partition.h), the same from the positions in
// memory and from the file, and the block of a vertex follows from its position.
TEST(Partition, CodeRangesOfEqualCountsFromMemoryOrTheFile) {
  const std::string path = temp("cube_ranges.ply");
  const Mesh m = noisy_cube(path);
  const int n = m.num_vertices();
  const auto layout = io::streamable_ply(path);
  ASSERT_TRUE(layout);
  block::Communicator one;
  for (const int blocks : {1, 2, 6, 7, n, n + 98}) {
    const block::CodeRanges want = block::code_ranges(m.V, blocks);
    const block::CodeRanges got = block::code_ranges(*layout, blocks, one);
    EXPECT_EQ(want.first, got.first) << blocks << " blocks";
    EXPECT_EQ(want.lo, got.lo);
    EXPECT_EQ(want.hi, got.hi);
    ASSERT_EQ(want.count(), blocks);
    const std::vector<int> owner = block::morton_blocks(m.V, blocks);
    std::vector<int> counts(blocks, 0);
    for (int v = 0; v < n; ++v) ++counts[owner[v]];
    // The noisy cube has no two vertices of one code: every block holds its share.
    for (int b = 0; b < blocks; ++b) {
      const long long from = (static_cast<long long>(b) * n + blocks - 1) / blocks;
      const long long to = (static_cast<long long>(b + 1) * n + blocks - 1) / blocks;
      EXPECT_EQ(counts[b], to - from) << "block " << b << " of " << blocks;
    }
    // Code order is block order.
    for (int v = 0; v < n; ++v)
      for (int u : {0, n / 2, n - 1})
        if (want.code(m.V.row(v).transpose()) < want.code(m.V.row(u).transpose())) EXPECT_LE(owner[v], owner[u]);
  }
  // Vertices of one position stay in one block, however the counts fall.
  Positions V(40, 3);
  for (int i = 0; i < 40; ++i) V.row(i) = (i < 30 ? Vec3(1, 2, 3) : Vec3(i, 0, 0)).transpose();
  const std::vector<int> owner = block::morton_blocks(V, 4);
  for (int i = 1; i < 30; ++i) EXPECT_EQ(owner[i], owner[0]);
}

TEST(PlyStream, SaysWhyAFileDoesNotStream) {
  const Mesh m = make_cube(3).mesh;
  std::string why;
  write_mesh(temp("ascii.ply"), m, Encoding::Ascii);
  EXPECT_FALSE(io::streamable_ply(temp("ascii.ply"), &why));
  EXPECT_EQ(why, "ASCII PLY");
  MeshAttributes colour;
  colour.vertex.push_back({"red", "uchar", {}, std::vector<double>(static_cast<size_t>(m.num_vertices()), 7.0), {}});
  write_mesh(temp("red.ply"), m, Encoding::Default, colour);
  EXPECT_FALSE(io::streamable_ply(temp("red.ply"), &why));
  EXPECT_NE(why.find("red"), std::string::npos) << why;
  // A quad where the file's length allows triangles only if another face is shorter.
  write_mesh(temp("tri.ply"), m);
  std::string bin = bytes_of(temp("tri.ply"));
  const size_t faces = bin.size() - static_cast<size_t>(m.num_faces()) * 13;
  bin[faces] = 4;  // the first face claims 4 corners
  std::ofstream(temp("quad.ply"), std::ios::binary) << bin;
  const auto layout = io::streamable_ply(temp("quad.ply"));
  ASSERT_TRUE(layout);
  EXPECT_THROW(io::read_ply_triangles(*layout), NotRunnableFromFile);
}

TEST(FileBlocks, CutsWhatExtractBlockCutsAlsoWhenTheRegionMustGrow) {
  const std::string path = temp("cube_blocks.ply");
  const Mesh m = noisy_cube(path);
  const Csr vf = block::checked_vertex_faces(m.F, m.num_vertices());
  const std::vector<int> owner = block::morton_blocks(m.V, 6);
  const auto layout = io::streamable_ply(path);
  ASSERT_TRUE(layout);
  block::Communicator one;
  const block::CodeRanges ranges = block::code_ranges(*layout, 6, one);
  block::ExtractScratch ex;
  // Cells of 10 and of 0.5 edge lengths for 8 rings: the small cells start with a region
  // far narrower than the halo, which must be widened several times.
  for (const double cell : {10.0, 0.5}) {
    block::FileBlocks source(*layout, ranges, cell);
    for (int b = 0; b < 6; ++b) {
      const block::Block want = block::extract_block(m, vf, owner, b, 8, ex);
      const block::Block got = source.extract(b, 8);
      expect_same_block(want, got, "block " + std::to_string(b) + ", cell " + std::to_string(cell));
      // Every vertex of the part lies in the region it was cut from (step 0 skips a block
      // whose region holds no moved vertex).
      for (int v : got.vertex_ids) EXPECT_TRUE(source.may_hold(b, m.V.row(v).transpose())) << "vertex " << v;
    }
    if (cell < 1) EXPECT_GT(source.face_passes(), 12) << "the small cells never made a region grow";
    else EXPECT_EQ(source.face_passes(), 6);
  }
}

// Each rank of several reads only its share of the file (1/P of the positions and of the
// faces, byte for byte) and gets from the others what its blocks need: every block it cuts
// equals extract_block's on the whole mesh. With cells too small for the halo the regions
// must grow past what the share holds, and those cuts read the file (counted).
TEST(RankShare, EachRankReadsItsShareAndCutsWhatTheWholeMeshGives) {
  const std::string path = temp("cube_share.ply");
  const Mesh m = noisy_cube(path);
  const Csr vf = block::checked_vertex_faces(m.F, m.num_vertices());
  constexpr int kBlocks = 7;
  const std::vector<int> owner = block::morton_blocks(m.V, kBlocks);
  for (const int ranks : {2, 3}) {
    for (const double cell : {10.0, 0.5}) {
      test_ranks::ThreadRanks all(ranks);
      all.run([&](test_ranks::ThreadRanks::Rank& comm) {
        const auto layout = io::streamable_ply(path);  // this rank's own count of bytes read
        ASSERT_TRUE(layout);
        const block::CodeRanges ranges = block::code_ranges(*layout, kBlocks, comm);
        const std::uint64_t before = *layout->bytes_read;
        block::FileBlocks source(*layout, ranges, cell, &comm);
        const auto [vb, ve] = block::row_share(layout->num_vertices, comm.rank(), ranks);
        const auto [fb, fe] = block::row_share(layout->num_faces, comm.rank(), ranks);
        EXPECT_EQ(*layout->bytes_read - before, layout->vertex_stride * static_cast<std::uint64_t>(ve - vb) +
                                                    layout->face_stride() * static_cast<std::uint64_t>(fe - fb))
            << "rank " << comm.rank() << " of " << ranks << " read more than its share";
        block::ExtractScratch ex;
        for (int b = 0; b < kBlocks; ++b) {
          if (block::rank_of_block(b, kBlocks, ranks) != comm.rank()) continue;
          const block::Block want = block::extract_block(m, vf, owner, b, 8, ex);
          const std::uint64_t cut_from = *layout->bytes_read;
          const block::Block got = source.extract(b, 8, true);
          expect_same_block(want, got, "block " + std::to_string(b) + ", " + std::to_string(ranks) + " ranks, cell " + std::to_string(cell));
          if (cell > 1) EXPECT_EQ(*layout->bytes_read, cut_from) << "a cut within the share read the file";
          EXPECT_TRUE(same_bits(source.rows(got.vertex_ids), want.mesh.V)) << "the share's rows";
        }
        if (cell > 1) EXPECT_EQ(source.file_cuts(), 0);
        else EXPECT_GT(source.file_cuts(), 0) << "the small cells never grew past the share";
        // The exchanges in rounds of 50 rows and faces (instead of one) gather the same share.
        const block::CellGrid grid(ranges.lo, (ranges.hi - ranges.lo).maxCoeff(), cell / 4);
        const block::RankShare one = block::gather_rank_share(*layout, ranges, grid, 4, comm);
        const block::RankShare many = block::gather_rank_share(*layout, ranges, grid, 4, comm, 50);
        EXPECT_EQ(one.vertex_ids, many.vertex_ids);
        EXPECT_TRUE(same_bits(one.rows, many.rows));
        EXPECT_EQ(one.face_ids, many.face_ids);
        EXPECT_EQ(one.faces, many.faces);
        EXPECT_TRUE(std::is_sorted(many.face_ids.begin(), many.face_ids.end()));
      });
    }
  }
}

// A block's region leaves out the far side of a larger mesh, so that step 0 can skip blocks
// far from every moved vertex.
TEST(FileBlocks, RegionsHoldTheirPartsAndLeaveOutFarVertices) {
  const std::string path = temp("cube40.ply");
  Mesh m = make_cube(40).mesh;
  write_mesh(path, m);
  const auto layout = io::streamable_ply(path);
  ASSERT_TRUE(layout);
  block::Communicator one;
  const block::CodeRanges ranges = block::code_ranges(*layout, 12, one);
  block::FileBlocks source(*layout, ranges, 3.0);
  for (int b = 0; b < 12; ++b) {
    const block::Block got = source.extract(b, 3);
    int outside = 0;
    for (int v = 0; v < m.num_vertices(); ++v) {
      const bool may = source.may_hold(b, m.V.row(v).transpose());
      if (std::binary_search(got.vertex_ids.begin(), got.vertex_ids.end(), v)) EXPECT_TRUE(may) << "vertex " << v;
      outside += !may;
    }
    EXPECT_GT(outside, m.num_vertices() / 2) << "block " << b << " of 12";
  }
  EXPECT_TRUE(source.may_hold(12 + 1, m.V.row(0).transpose())) << "a block never cut";
}

TEST(DenoiseFile, WritesTheBytesOfTheInCoreResult) {
  const std::string path = temp("cube_in.ply");
  const Mesh m = noisy_cube(path);
  const DenoiseResult want = denoise(m, build_topology(m.F, m.num_vertices()));
  write_mesh(temp("want.ply"), Mesh{want.V, m.F});
  for (const std::string scratch : {std::string(), temp("")}) {
    BlockedReport report;
    const DenoiseResult got = denoise_file_in_blocks(path, temp("got.ply"), {}, {.blocks = 5, .scratch = scratch}, &report);
    EXPECT_EQ(bytes_of(temp("got.ply")), bytes_of(temp("want.ply"))) << "scratch '" << scratch << "'";
    EXPECT_TRUE(same_bits(got.V, want.V));
    EXPECT_EQ(got.model, want.model);
    EXPECT_TRUE(report.from_file);
    EXPECT_EQ(report.blocks, 5);
    EXPECT_GE(report.face_passes, 5);
  }
}

TEST(DenoiseFile, RefusesWhatItCannotRunFrom) {
  const Mesh m = make_cube(10).mesh;
  write_mesh(temp("ascii_in.ply"), m, Encoding::Ascii);
  EXPECT_THROW(denoise_file_in_blocks(temp("ascii_in.ply"), temp("out.ply"), {}, {.blocks = 2}), NotRunnableFromFile);
  // An unused vertex: read_mesh would remove it.
  Mesh extra = m;
  extra.V.conservativeResize(m.V.rows() + 1, 3);
  extra.V.row(m.V.rows()) = Vec3(9, 9, 9).transpose();
  write_mesh(temp("unused.ply"), extra);
  EXPECT_THROW(denoise_file_in_blocks(temp("unused.ply"), temp("out.ply"), {}, {.blocks = 2}), NotRunnableFromFile);
  EXPECT_FALSE(std::filesystem::exists(temp("out.ply")));
  EXPECT_THROW(denoise_file_in_blocks(temp("missing.ply"), temp("out.ply"), {}, {.blocks = 2}), InputError);
  EXPECT_FALSE(std::filesystem::exists(temp("out.ply")));
}

// The checks of read_mesh run on the blocks (FileBlocks::extract with its check), each block
// checking the vertices whose faces are all in its region: a fault is found by the block that
// owns it, in whichever block it lies, and named by its numbers in the file.
TEST(DenoiseFile, FindsFaultsInAnyBlock) {
  Mesh cube = make_cube(10).mesh;
  cube.V = add_gaussian_noise(cube, 0.2, 3);
  const Eigen::Index F = cube.F.rows();
  const auto refused = [&](const Mesh& m, const std::string& name) {
    write_mesh(temp(name), m);
    for (int blocks : {1, 5, 9}) {
      try {
        denoise_file_in_blocks(temp(name), temp("out.ply"), {}, {.blocks = blocks});
        ADD_FAILURE() << name << " ran from the file in " << blocks << " blocks";
      } catch (const NotRunnableFromFile& e) {
        EXPECT_FALSE(std::filesystem::exists(temp("out.ply")));
        if (blocks == 9) return std::string(e.what());
      }
    }
    return std::string();
  };
  for (const Eigen::Index f : {Eigen::Index{0}, F / 2, F - 1}) {
    // A face repeated at the end (read_mesh removes the copy): its edges have three faces.
    Mesh twice = cube;
    twice.F.conservativeResize(F + 1, 3);
    twice.F.row(F) = cube.F.row(f);
    const std::string why = refused(twice, "twice.ply");
    bool named = false;  // one of the face's edges, by its vertices in the file
    for (int k = 0; k < 3; ++k) {
      const int a = cube.F(f, k), b = cube.F(f, (k + 1) % 3);
      named |= why.find("non-manifold edge (" + std::to_string(std::min(a, b)) + ", " + std::to_string(std::max(a, b)) +
                        ") is shared by 3 faces") != std::string::npos;
    }
    EXPECT_TRUE(named) << why;
  }
  // Two cubes joined at one corner, the second one's copy of it dropped: a pinch point
  // (read_mesh splits it), found by the block that owns the corner.
  Mesh pinched = cube;
  const int n = static_cast<int>(cube.V.rows());
  int corner = 0;  // the cube's lowest corner
  for (int v = 0; v < n; ++v)
    if (cube.V.row(v).sum() < cube.V.row(corner).sum()) corner = v;
  const auto copy = [&](int v) { return v == corner ? corner : n + (v < corner ? v : v - 1); };
  pinched.V.conservativeResize(2 * n - 1, 3);
  pinched.F.conservativeResize(2 * F, 3);
  for (int v = 0; v < n; ++v)
    if (v != corner) pinched.V.row(copy(v)) = 2 * cube.V.row(corner) - cube.V.row(v);
  for (Eigen::Index f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) pinched.F(F + f, k) = copy(cube.F(f, k));
  const std::string pinch = refused(pinched, "pinched.ply");
  EXPECT_NE(pinch.find("vertex " + std::to_string(corner) + " joins 2 fans"), std::string::npos) << pinch;
}
