#pragma once
// block::Communicator over MPI_COMM_WORLD (mrfmesh-mpi only; the library has no MPI).

#include <string>

#include "block/communicator.h"

namespace mrfmesh::mpi {

class MpiCommunicator : public block::Communicator {
 public:
  MpiCommunicator();
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void sum(util::ExactSum& x) override;
  void sum(std::vector<long long>& x) override;
  void gather(std::vector<double>& values) override;
  void max(std::vector<double>& x) override;
  void max(std::vector<int>& x) override;
  void share_rows(std::vector<int>& ids, std::vector<double>& rows) override;
  void broadcast(std::string& text) override;
  void agree(std::string& error) override;
  void exchange(const std::vector<std::vector<int>>& out, std::vector<std::vector<int>>& in) override;
  void exchange(const std::vector<std::vector<double>>& out, std::vector<std::vector<double>>& in) override;
  /// Processes of this run on this machine (for the default thread count).
  int local_size() const { return local_size_; }

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
};

}  // namespace mrfmesh::mpi
