// block::Communicator over MPI (mpi_communicator.h). Every operation is a collective that all
// ranks call in the same order (the steps of run_normal_rounds); the combinations are exact,
// so the result does not depend on the number of ranks.
#include "mpi/mpi_communicator.h"

#include <cstring>
#include <numeric>
#include <type_traits>

#include <mpi.h>

namespace mrfmesh::mpi {
namespace {

// Counts and offsets of each rank's share of an all-gather of `mine` elements.
std::vector<int> counts_of(int mine, int size, std::vector<int>& offsets) {
  std::vector<int> counts(size);
  MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  offsets.assign(size, 0);
  for (int r = 1; r < size; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  return counts;
}

// One list per rank out, one per rank in: MPI_Alltoall of the sizes, MPI_Alltoallv of the data.
template <class T>
void all_to_all(const std::vector<std::vector<T>>& out, std::vector<std::vector<T>>& in, MPI_Datatype type, int size) {
  std::vector<int> send_counts(size), recv_counts(size), send_offsets(size, 0), recv_offsets(size, 0);
  for (int r = 0; r < size; ++r) send_counts[r] = static_cast<int>(out[r].size());
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  for (int r = 1; r < size; ++r) {
    send_offsets[r] = send_offsets[r - 1] + send_counts[r - 1];
    recv_offsets[r] = recv_offsets[r - 1] + recv_counts[r - 1];
  }
  std::vector<T> send, recv(static_cast<size_t>(recv_offsets.back() + recv_counts.back()));
  for (const auto& part : out) send.insert(send.end(), part.begin(), part.end());
  MPI_Alltoallv(send.data(), send_counts.data(), send_offsets.data(), type, recv.data(), recv_counts.data(),
                recv_offsets.data(), type, MPI_COMM_WORLD);
  in.assign(size, {});
  for (int r = 0; r < size; ++r) in[r].assign(recv.begin() + recv_offsets[r], recv.begin() + recv_offsets[r] + recv_counts[r]);
}

}  // namespace

void MpiCommunicator::exchange(const std::vector<std::vector<int>>& out, std::vector<std::vector<int>>& in) {
  all_to_all(out, in, MPI_INT, size_);
}

void MpiCommunicator::exchange(const std::vector<std::vector<double>>& out, std::vector<std::vector<double>>& in) {
  all_to_all(out, in, MPI_DOUBLE, size_);
}

MpiCommunicator::MpiCommunicator() {
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm local;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
  MPI_Comm_size(local, &local_size_);
  MPI_Comm_free(&local);
}

void MpiCommunicator::sum(util::ExactSum& x) {
  static_assert(std::is_trivially_copyable_v<util::ExactSum>);
  std::vector<util::ExactSum> all(size_);
  MPI_Allgather(&x, sizeof x, MPI_BYTE, all.data(), sizeof x, MPI_BYTE, MPI_COMM_WORLD);
  util::ExactSum total;
  for (const util::ExactSum& part : all) total.add(part);  // exact: the order does not matter
  x = total;
}

void MpiCommunicator::sum(std::vector<long long>& x) {
  MPI_Allreduce(MPI_IN_PLACE, x.data(), static_cast<int>(x.size()), MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD);
}

void MpiCommunicator::gather(std::vector<double>& values) {
  std::vector<int> offsets;
  const std::vector<int> counts = counts_of(static_cast<int>(values.size()), size_, offsets);
  std::vector<double> all(static_cast<size_t>(offsets.back() + counts.back()));
  MPI_Allgatherv(values.data(), static_cast<int>(values.size()), MPI_DOUBLE, all.data(), counts.data(), offsets.data(),
                 MPI_DOUBLE, MPI_COMM_WORLD);
  values = std::move(all);
}

void MpiCommunicator::max(std::vector<double>& x) {
  MPI_Allreduce(MPI_IN_PLACE, x.data(), static_cast<int>(x.size()), MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
}

void MpiCommunicator::max(std::vector<int>& x) {
  MPI_Allreduce(MPI_IN_PLACE, x.data(), static_cast<int>(x.size()), MPI_INT, MPI_MAX, MPI_COMM_WORLD);
}

void MpiCommunicator::share_rows(std::vector<int>& ids, std::vector<double>& rows) {
  std::vector<int> offsets;
  std::vector<int> counts = counts_of(static_cast<int>(ids.size()), size_, offsets);
  std::vector<int> all_ids(static_cast<size_t>(offsets.back() + counts.back()));
  MPI_Allgatherv(ids.data(), static_cast<int>(ids.size()), MPI_INT, all_ids.data(), counts.data(), offsets.data(), MPI_INT,
                 MPI_COMM_WORLD);
  // The rows as one datatype of 3 doubles: counts and offsets stay in rows, so the int
  // arguments hold up to 2^31 vertices over all ranks (in doubles they overflowed at 715M).
  MPI_Datatype row;
  MPI_Type_contiguous(3, MPI_DOUBLE, &row);
  MPI_Type_commit(&row);
  std::vector<double> all_rows(3 * all_ids.size());
  MPI_Allgatherv(rows.data(), static_cast<int>(ids.size()), row, all_rows.data(), counts.data(), offsets.data(), row,
                 MPI_COMM_WORLD);
  MPI_Type_free(&row);
  ids = std::move(all_ids);
  rows = std::move(all_rows);
}

namespace {

// `text` of rank `root` -> every rank.
void broadcast_from(int root, std::string& text) {
  long long length = static_cast<long long>(text.size());
  MPI_Bcast(&length, 1, MPI_LONG_LONG, root, MPI_COMM_WORLD);
  text.resize(static_cast<size_t>(length));
  MPI_Bcast(text.data(), static_cast<int>(length), MPI_CHAR, root, MPI_COMM_WORLD);
}

}  // namespace

void MpiCommunicator::broadcast(std::string& text) { broadcast_from(0, text); }

void MpiCommunicator::agree(std::string& error) {
  int mine = error.empty() ? size_ : rank_, lowest = size_;
  MPI_Allreduce(&mine, &lowest, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (lowest == size_) return;  // no rank has one
  broadcast_from(lowest, error);
}

}  // namespace mrfmesh::mpi
