#pragma once
// The median of non-negative values by a parallel histogram of their bit patterns (used by
// the label step and the bias correction of the normal field). In two stages, so that parts
// of a mesh (blocks, MPI ranks) can each count and collect their own values: the counts of
// all parts give the bucket that holds the median, the parts' values in that bucket give
// the median itself (solve/normal_rounds.h).

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

namespace mrfmesh::normal_field {

// Values must be >= +0 and not NaN (angles, norms): then their bit patterns sort like the
// values, and the top 16 bits (sign, exponent, 4 mantissa bits) are a monotone bucket.
inline int median_bucket(double x) { return static_cast<int>(std::bit_cast<std::uint64_t>(x) >> 48); }

/// Counts of the values per bucket; counts of several parts add exactly.
struct MedianHistogram {
  static constexpr int kBuckets = 1 << 16;
  std::vector<long long> counts = std::vector<long long>(kBuckets, 0);
  void add(const MedianHistogram& other) {
    for (int b = 0; b < kBuckets; ++b) counts[b] += other.counts[b];
  }
};

/// Where the median lies: the element at index count/2 of the sorted values (nth_element's
/// middle element), which is the rank-th smallest of the values in `bucket`.
struct MedianBucket {
  long long count = 0;  // values counted (0: no median, it is taken as 0)
  int bucket = 0;
  long long rank = 0;
};

/// Adds value(i) for i in [0, size) with keep(i) to `hist`. `value` is called again by
/// collect_median_bucket and must give the same bits (a stored array, or a norm computed
/// where it is read).
template <class Value, class Keep>
void count_for_median(int size, Value value, Keep keep, int threads, MedianHistogram& hist) {
  if (threads <= 1 || size < MedianHistogram::kBuckets) {  // a small part: thread-local counts would cost more
    for (int i = 0; i < size; ++i)
      if (keep(i)) ++hist.counts[median_bucket(value(i))];
    return;
  }
#pragma omp parallel num_threads(threads)
  {
    std::vector<long long> local(MedianHistogram::kBuckets, 0);
#pragma omp for schedule(static) nowait
    for (int i = 0; i < size; ++i)
      if (keep(i)) ++local[median_bucket(value(i))];
#pragma omp critical
    for (int b = 0; b < MedianHistogram::kBuckets; ++b) hist.counts[b] += local[b];  // integer sums: exact in any order
  }
}

inline MedianBucket locate_median(const MedianHistogram& hist) {
  MedianBucket m;
  for (long long h : hist.counts) m.count += h;
  if (m.count == 0) return m;
  m.rank = m.count / 2;
  while (m.rank >= hist.counts[m.bucket]) m.rank -= hist.counts[m.bucket++];
  return m;
}

/// Appends the kept values of bucket `where.bucket` to `out`.
template <class Value, class Keep>
void collect_median_bucket(int size, Value value, Keep keep, const MedianBucket& where, std::vector<double>& out) {
  for (int i = 0; i < size; ++i)
    if (keep(i)) {
      const double x = value(i);
      if (median_bucket(x) == where.bucket) out.push_back(x);
    }
}

/// The median from the values of its bucket (all parts', in any order): an order statistic,
/// so the same for any order of the parts and any thread count.
inline double select_median(const MedianBucket& where, std::vector<double>& values) {
  if (where.count == 0) return 0;
  std::nth_element(values.begin(), values.begin() + where.rank, values.end());
  return values[where.rank];
}

// The median of value(i), i in [0, size), with keep(i), of one part holding all values. A
// serial nth_element over the 3M edges of the 1M-vertex cube took a tenth of the run time,
// 50 times a round; the histogram leaves it one bucket.
template <class Value, class Keep>
double median_of_nonnegative(int size, Value value, Keep keep, int threads, std::vector<double>& work) {
  MedianHistogram hist;
  count_for_median(size, value, keep, threads, hist);
  const MedianBucket where = locate_median(hist);
  work.clear();
  if (where.count > 0) collect_median_bucket(size, value, keep, where, work);
  return select_median(where, work);
}

}  // namespace mrfmesh::normal_field
