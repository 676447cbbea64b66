#pragma once
// Where the blocks of an out-of-core run wait between the steps of a round (issue 16;
// docs/scale.md): one directory per run, removed when the store is destroyed (also when the
// run fails). Per block a static file (its part of the mesh, its topology and ownership,
// written once), a live file (NormalRoundsPart::Live, rewritten after every step) and the
// values of the last median count; the positions apart, since most steps do not move them. Raw native-endian arrays: the files live only as long
// as the run that wrote them, on the machine that wrote them.

#include <cstdint>
#include <string>
#include <vector>

#include "block/blocks.h"
#include "solve/normal_rounds.h"
#include "util/heap.h"

namespace mrfmesh::block {

class BlockStore {
 public:
  /// Creates a fresh directory under `parent` (InputError naming it if that fails).
  explicit BlockStore(const std::string& parent);
  ~BlockStore();
  BlockStore(const BlockStore&) = delete;
  BlockStore& operator=(const BlockStore&) = delete;

  void save_static(const Block& block, const std::vector<std::uint8_t>& movable);
  void load_static(int id, Block& block, std::vector<std::uint8_t>& movable);
  /// The live state; its positions only when `positions` (else the last saved ones stay:
  /// the label steps do not move vertices).
  void save_live(int id, const solve::NormalRoundsPart::Live& live, bool positions);
  solve::NormalRoundsPart::Live load_live(int id);
  void save_values(int id, const std::vector<double>& values);
  std::vector<double> load_values(int id);
  /// Any other array of doubles of a block, under a name of its own (the low-pass's rows of
  /// each batch, block/blocked_low_pass.h).
  void save_doubles(int id, const std::string& kind, const std::vector<double>& values);
  std::vector<double> load_doubles(int id, const std::string& kind);

  std::uint64_t bytes_written() const { return written_; }
  std::uint64_t bytes_read() const { return read_; }
  const std::string& directory() const { return dir_; }

 private:
  std::string path(int id, const char* kind) const;
  // Blocks are loaded and freed seven times per round, each time hundreds of MB of arrays:
  // freed memory stays in the heap for the next block (util/heap.h).
  util::KeepFreedMemory keep_{util::HeapPolicy::AllArrays};
  std::string dir_;
  std::uint64_t written_ = 0, read_ = 0;
};

}  // namespace mrfmesh::block
