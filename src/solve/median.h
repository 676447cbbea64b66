#pragma once
// The median of non-negative values by histograms of their bit patterns (used by the label
// step and the bias correction of the normal field), in stages, so that parts of a mesh
// (blocks, MPI ranks) can each count and collect their own values: the counts of all parts
// give the bucket of the top 16 bits that holds the median, counts of the next 16 bits
// within it narrow it to a bucket of the top 32 bits, and the parts' values in that bucket
// (a few thousand of a billion) give the median itself (solve/normal_rounds.h).

#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

namespace mrfmesh::normal_field {

// Values must be >= +0 and not NaN (angles, norms): then their bit patterns sort like the
// values, and any run of top bits is a monotone bucket.
inline std::uint64_t value_bits(double x) { return std::bit_cast<std::uint64_t>(x); }

/// Counts of the values per bucket; counts of several parts add exactly.
struct MedianHistogram {
  static constexpr int kBuckets = 1 << 16;
  std::vector<long long> counts = std::vector<long long>(kBuckets, 0);
};

/// Where the median lies: the element at index count/2 of the sorted values (nth_element's
/// middle element), which is the rank-th smallest of the values whose top bits
/// (bits >> shift) are `prefix`.
struct MedianBucket {
  long long count = 0;  // values counted (0: no median, it is taken as 0)
  std::uint64_t prefix = 0;
  int shift = 64;       // 64: every value (before the first histogram)
  long long rank = 0;
  long long size = 0;   // values the bucket holds (set by narrow_median)
  bool holds(double x) const { return shift == 64 || (value_bits(x) >> shift) == prefix; }
  // The histogram bucket of x one level below this one (16 more bits).
  int sub_bucket(double x) const { return static_cast<int>((value_bits(x) >> (shift - 16)) & 0xffff); }
};

/// Adds value(i) for i in [0, size) with keep(i) and where.holds(value(i)) to `hist`, by
/// their next 16 bits. `value` is called again by the later stages and must give the same
/// bits (a stored array, or a norm computed where it is read).
template <class Value, class Keep>
void count_for_median(int size, Value value, Keep keep, int threads, MedianHistogram& hist, const MedianBucket& where = {}) {
  if (threads <= 1 || size < MedianHistogram::kBuckets) {  // a small part: thread-local counts would cost more
    for (int i = 0; i < size; ++i)
      if (keep(i)) {
        const double x = value(i);
        if (where.holds(x)) ++hist.counts[where.sub_bucket(x)];
      }
    return;
  }
#pragma omp parallel num_threads(threads)
  {
    // 32-bit counts: one call counts fewer than 2^31 values (an int range), and a thread's
    // table is then 256 KB instead of 512 (live at the default's peak, docs/limits.md).
    std::vector<std::uint32_t> local(MedianHistogram::kBuckets, 0);
#pragma omp for schedule(static) nowait
    for (int i = 0; i < size; ++i)
      if (keep(i)) {
        const double x = value(i);
        if (where.holds(x)) ++local[where.sub_bucket(x)];
      }
#pragma omp critical
    for (int b = 0; b < MedianHistogram::kBuckets; ++b) hist.counts[b] += local[b];  // integer sums: exact in any order
  }
}

/// The bucket one level below `where` that holds the median, from the counts of its values
/// (all values for the first level).
inline MedianBucket narrow_median(const MedianBucket& where, const MedianHistogram& hist) {
  MedianBucket m = where;
  if (where.shift == 64) {
    m.count = 0;
    for (long long h : hist.counts) m.count += h;
    if (m.count == 0) return m;
    m.rank = m.count / 2;
    m.prefix = 0;
  }
  int b = 0;
  while (m.rank >= hist.counts[b]) m.rank -= hist.counts[b++];
  m.size = hist.counts[b];
  m.prefix = (where.shift == 64 ? 0 : where.prefix << 16) | static_cast<std::uint64_t>(b);
  m.shift = where.shift - 16;
  return m;
}

/// Appends the kept values that `where` holds to `out`.
template <class Value, class Keep>
void collect_median_bucket(int size, Value value, Keep keep, const MedianBucket& where, std::vector<double>& out) {
  for (int i = 0; i < size; ++i)
    if (keep(i)) {
      const double x = value(i);
      if (where.holds(x)) out.push_back(x);
    }
}

/// The median from the values of its bucket (all parts', in any order): an order statistic,
/// so the same for any order of the parts and any thread count.
inline double select_median(const MedianBucket& where, std::vector<double>& values) {
  if (where.count == 0) return 0;
  std::nth_element(values.begin(), values.begin() + where.rank, values.end());
  return values[where.rank];
}

}  // namespace mrfmesh::normal_field
