#pragma once
// The median of non-negative values by a parallel histogram of their bit patterns (used by
// the label step and the bias correction of the normal field).

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

namespace mrfmesh::normal_field {

// The element at index count/2 of the sorted value(i), i in [0, size), with keep(i) (the
// median the code always took: nth_element's middle element), or 0 when none is kept.
// `value` is called twice per index and must give the same bits both times (a stored array,
// or a norm computed where it is read, without an array for it). All values must be
// >= +0 and not NaN (angles, norms): then their bit patterns sort like the values, and a
// parallel histogram of the top 16 bits (sign, exponent, 4 mantissa bits) finds the bucket
// that holds the median; nth_element then runs on that bucket only. A serial nth_element
// over the 3M edges of the 1M-vertex cube took a tenth of the run time, 50 times a round.
// The value is the order statistic, so it is the same as before and for any thread count.
template <class Value, class Keep>
double median_of_nonnegative(int size, Value value, Keep keep, int threads, std::vector<double>& work) {
  constexpr int kBuckets = 1 << 16;
  const auto bucket = [](double x) { return static_cast<int>(std::bit_cast<std::uint64_t>(x) >> 48); };
  std::vector<long long> hist(kBuckets, 0);
#pragma omp parallel num_threads(threads)
  {
    std::vector<long long> local(kBuckets, 0);
#pragma omp for schedule(static) nowait
    for (int i = 0; i < size; ++i)
      if (keep(i)) ++local[bucket(value(i))];
#pragma omp critical
    for (int b = 0; b < kBuckets; ++b) hist[b] += local[b];  // integer sums: exact in any order
  }
  long long count = 0;
  for (long long h : hist) count += h;
  if (count == 0) return 0;
  long long rank = count / 2;
  int b = 0;
  while (rank >= hist[b]) rank -= hist[b++];
  work.clear();
  for (int i = 0; i < size; ++i)
    if (keep(i)) {
      const double x = value(i);
      if (bucket(x) == b) work.push_back(x);
    }
  std::nth_element(work.begin(), work.begin() + rank, work.end());
  return work[rank];
}


}  // namespace mrfmesh::normal_field
