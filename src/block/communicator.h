#pragma once
// What the blocks of one run share when they are spread over several processes (MPI ranks,
// src/mpi/): the global statistics and the positions between rounds. In one process every
// operation leaves its argument as it is (each process holds all blocks' contributions).
// Every combination is exact and independent of the ranks' order: integer sums, exact sums
// (util::ExactSum) and the union of values or rows, so any number of ranks gives the same
// bits (issue 16; docs/scale.md).

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "mrfmesh/errors.h"
#include "util/exact_sum.h"

namespace mrfmesh::block {

class Communicator {
 public:
  virtual ~Communicator() = default;
  virtual int rank() const { return 0; }
  virtual int size() const { return 1; }
  /// This process's share of a sum -> the sum over all processes.
  virtual void sum(util::ExactSum&) {}
  virtual void sum(std::vector<long long>&) {}
  /// Each process's values -> all processes' values, in rank order.
  virtual void gather(std::vector<double>&) {}
  /// Element-wise maximum over the processes (the noise estimate's samples: each one is
  /// fitted by one process, the others hold -1 or 0).
  virtual void max(std::vector<double>&) {}
  virtual void max(std::vector<int>&) {}
  /// (index, 3 doubles) rows of each process -> everyone's, in rank order.
  virtual void share_rows(std::vector<int>& ids, std::vector<double>& rows) { (void)ids, (void)rows; }
  /// Rank 0's text -> every rank (the name of the output's temporary file, write_parts.h).
  virtual void broadcast(std::string& text) { (void)text; }
  /// Each process's error (empty: none) -> the error of the lowest process that has one, on
  /// every process (empty when none has).
  virtual void agree(std::string& error) { (void)error; }
  /// Point to point, one list per rank: `out[r]` goes to rank r, `in[r]` arrives from it
  /// (indices once, to set up a halo exchange; rows every round).
  virtual void exchange(const std::vector<std::vector<int>>& out, std::vector<std::vector<int>>& in) { in = out; }
  virtual void exchange(const std::vector<std::vector<double>>& out, std::vector<std::vector<double>>& in) { in = out; }
  /// Whether this process writes the output (rank 0).
  bool leader() const { return rank() == 0; }
};

/// step() on every process; a fault any of them meets (InputError, or NotRunnableFromFile:
/// the file must be read into memory) is thrown on all of them, the lowest process's, with
/// its type, so that none is left waiting in the next collective step.
template <class Step>
void agreed(Communicator& comm, Step&& step) {
  std::string error;
  try {
    step();
  } catch (const NotRunnableFromFile& e) {
    error = std::string("N") + e.what();
  } catch (const InputError& e) {
    error = std::string("I") + e.what();
  }
  comm.agree(error);
  if (!error.empty() && error[0] == 'N') throw NotRunnableFromFile(error.substr(1));
  if (!error.empty()) throw InputError(error.substr(1));
}

/// The rank that holds block b of `count`: contiguous runs of the Morton order, so each
/// rank's blocks are next to each other (less halo exchanged).
inline int rank_of_block(int b, int count, int ranks) {
  return static_cast<int>(static_cast<long long>(b) * ranks / std::max(1, count));
}

}  // namespace mrfmesh::block
