// Work split into one contiguous block per OpenMP thread, for loops whose output must not
// depend on the thread count (the remesher's and the assembly pattern's, rebuilt at every
// remesh): what a thread writes depends only on its block, and the blocks are joined in
// order.
#pragma once

#include <omp.h>

#include <cstddef>
#include <utility>
#include <vector>

namespace slidewave::solver {

// The block [first, last) of [0, n) that thread `id` of `threads` takes (the blocks a static
// schedule gives, in thread order).
inline std::pair<std::size_t, std::size_t> thread_block(std::size_t n, int id, int threads) {
  const auto bound = [&](int k) { return n / static_cast<std::size_t>(threads) * static_cast<std::size_t>(k) +
                                         n % static_cast<std::size_t>(threads) * static_cast<std::size_t>(k) / static_cast<std::size_t>(threads); };
  return {bound(id), bound(id + 1)};
}

// What add(k, out) appends to `out` for k = 0..n-1, in that order; add runs on all threads
// (it must only read shared state). The same list whatever the thread count.
template <typename T, typename Add>
std::vector<T> collect_in_order(std::size_t n, Add&& add) {
  std::vector<std::vector<T>> parts;
#pragma omp parallel
  {
    const int threads = omp_get_num_threads(), id = omp_get_thread_num();
#pragma omp single
    parts.resize(static_cast<std::size_t>(threads));
    const auto [first, last] = thread_block(n, id, threads);
    auto& mine = parts[static_cast<std::size_t>(id)];
    for (std::size_t k = first; k < last; ++k) add(k, mine);
  }
  std::size_t total = 0;
  for (const auto& part : parts) total += part.size();
  std::vector<T> all;
  all.reserve(total);
  for (const auto& part : parts) all.insert(all.end(), part.begin(), part.end());
  return all;
}

// The k < n with keep(k), in increasing order (keep on all threads, as above).
template <typename Keep>
std::vector<std::size_t> indices_where(std::size_t n, Keep&& keep) {
  return collect_in_order<std::size_t>(n, [&](std::size_t k, std::vector<std::size_t>& out) {
    if (keep(k)) out.push_back(k);
  });
}

// A loop over [0, n) whose outputs go where one pass in order would put them, in two passes
// over the threads' blocks: count(first, last) says how many outputs a block makes; once the
// counts are summed in block order, sized(total) runs on one thread (to size the outputs), then
// fill(first, last, start) writes a block's outputs from position `start`. Returns the total.
template <typename Count, typename Sized, typename Fill>
std::size_t count_then_fill(std::size_t n, Count&& count, Sized&& sized, Fill&& fill) {
  std::vector<std::size_t> start;
#pragma omp parallel
  {
    const int threads = omp_get_num_threads(), id = omp_get_thread_num();
#pragma omp single
    start.assign(static_cast<std::size_t>(threads) + 1, 0);
    const auto [first, last] = thread_block(n, id, threads);
    start[static_cast<std::size_t>(id) + 1] = count(first, last);
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t b = 0; b < static_cast<std::size_t>(threads); ++b) start[b + 1] += start[b];
      sized(start.back());
    }
    fill(first, last, start[static_cast<std::size_t>(id)]);
  }
  return start.back();
}

}  // namespace slidewave::solver
