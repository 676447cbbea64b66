#pragma once
// A sum whose terms are computed in parallel and added serially in index order, so that its
// bits do not depend on the thread count, with a buffer of one chunk of terms instead of one
// per index (the default's peak memory, docs/limits.md).

#include <algorithm>
#include <vector>

namespace mrfmesh::util {

/// sum over i in [0, count) of term(i), added in increasing i; term is called once per i, in
/// parallel within chunks of 2^16. `buffer` is scratch (kept by the caller across calls).
template <class Term>
double ordered_sum(long long count, Term term, int threads, std::vector<double>& buffer) {
  constexpr long long kChunk = 1 << 16;
  buffer.resize(static_cast<size_t>(std::min(count, kChunk)));
  double sum = 0;
  for (long long begin = 0; begin < count; begin += kChunk) {
    const int size = static_cast<int>(std::min(kChunk, count - begin));
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int i = 0; i < size; ++i) buffer[i] = term(begin + i);
    for (int i = 0; i < size; ++i) sum += buffer[i];
  }
  return sum;
}

}  // namespace mrfmesh::util
