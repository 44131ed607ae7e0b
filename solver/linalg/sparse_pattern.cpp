#include "solver/linalg/sparse_pattern.hpp"

#include "solver/mesh/thread_blocks.hpp"

#include <omp.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <utility>

namespace slidewave::solver::linalg {

namespace {

// The contiguous block of [0, n) that thread `id` of `threads` takes (thread_blocks.hpp), in
// this file's int indices.
std::pair<int, int> thread_block(int n, int id, int threads) {
  const auto [first, last] = solver::thread_block(static_cast<std::size_t>(n), id, threads);
  return {static_cast<int>(first), static_cast<int>(last)};
}

// Node -> elements (compressed rows, each node's elements in element order) and the node's
// local index in each. Threads count and fill contiguous blocks of elements: node a's entries
// from block t follow those of blocks < t, so the lists are in element order whatever the
// thread count.
template <int NPE>
void node_element_lists(int n_nodes, const std::vector<std::array<std::int32_t, NPE>>& element_nodes, std::vector<int>& start,
                        std::vector<std::int32_t>& node_elements, std::vector<std::uint8_t>& node_local) {
  const int n_elements = static_cast<int>(element_nodes.size());
  const auto n = static_cast<std::size_t>(n_nodes);
  start.assign(n + 1, 0);
  std::vector<int> counts;  // thread t's count of node a at [t * n + a], then its first position
#pragma omp parallel
  {
    const int threads = omp_get_num_threads(), id = omp_get_thread_num();
#pragma omp single
    counts.assign(static_cast<std::size_t>(threads) * n, 0);
    const auto [first, last] = thread_block(n_elements, id, threads);
    int* mine = counts.data() + static_cast<std::size_t>(id) * n;
    for (int e = first; e < last; ++e)
      for (const int node : element_nodes[static_cast<std::size_t>(e)]) ++mine[node];
#pragma omp barrier
#pragma omp for schedule(static)
    for (int a = 0; a < n_nodes; ++a) {
      int total = 0;
      for (int t = 0; t < threads; ++t) total += counts[static_cast<std::size_t>(t) * n + static_cast<std::size_t>(a)];
      start[static_cast<std::size_t>(a) + 1] = total;
    }
#pragma omp single
    {
      for (std::size_t a = 0; a < n; ++a) start[a + 1] += start[a];
      node_elements.resize(static_cast<std::size_t>(start[n]));
      node_local.resize(node_elements.size());
    }
#pragma omp for schedule(static)
    for (int a = 0; a < n_nodes; ++a) {
      int position = start[static_cast<std::size_t>(a)];
      for (int t = 0; t < threads; ++t) {
        int& count = counts[static_cast<std::size_t>(t) * n + static_cast<std::size_t>(a)];
        const int c = count;
        count = position;
        position += c;
      }
    }
    for (int e = first; e < last; ++e)
      for (int la = 0; la < NPE; ++la) {
        const int k = mine[element_nodes[static_cast<std::size_t>(e)][static_cast<std::size_t>(la)]]++;
        node_elements[static_cast<std::size_t>(k)] = e;
        node_local[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(la);
      }
  }
}

// Each node's neighbours (the union of its elements' nodes, sorted; compressed rows) and,
// for each element and local node, where the element's nodes are among that node's
// neighbours (element_offsets). A thread takes a block of nodes and keeps their lists in its
// own buffer, finding repeats by marking the nodes already listed for the current node, then
// copies them to their place; the offsets of a node's elements are written by its thread only.
template <int NPE>
void neighbour_lists(int n_nodes, const std::vector<std::array<std::int32_t, NPE>>& element_nodes, const std::vector<int>& node_element_start,
                     const std::vector<std::int32_t>& node_elements, const std::vector<std::uint8_t>& node_local,
                     std::vector<int>& neighbour_start, std::vector<std::int32_t>& neighbours, std::vector<std::uint16_t>& element_offsets) {
  const auto n = static_cast<std::size_t>(n_nodes);
  neighbour_start.assign(n + 1, 0);
  element_offsets.resize(element_nodes.size() * NPE * NPE);
  bool too_many = false;
#pragma omp parallel reduction(|| : too_many)
  {
    const int threads = omp_get_num_threads(), id = omp_get_thread_num();
    const auto [first, last] = thread_block(n_nodes, id, threads);
    std::vector<std::int32_t> mark(n, -1), mine;
    std::vector<std::uint16_t> offset(n, 0);  // a neighbour's index in the current node's list
    for (int a = first; a < last; ++a) {
      const std::size_t begin = mine.size();
      const auto k_begin = static_cast<std::size_t>(node_element_start[a]), k_end = static_cast<std::size_t>(node_element_start[a + 1]);
      for (std::size_t k = k_begin; k < k_end; ++k)
        for (const int node : element_nodes[static_cast<std::size_t>(node_elements[k])])
          if (mark[static_cast<std::size_t>(node)] != a) {
            mark[static_cast<std::size_t>(node)] = a;
            mine.push_back(node);
          }
      if (mine.size() == begin) mine.push_back(a);  // an unconnected node keeps its diagonal
      std::sort(mine.begin() + static_cast<std::ptrdiff_t>(begin), mine.end());
      const std::size_t count = mine.size() - begin;
      too_many = too_many || count > std::numeric_limits<std::uint16_t>::max();
      neighbour_start[static_cast<std::size_t>(a) + 1] = static_cast<int>(count);
      for (std::size_t j = 0; j < count; ++j) offset[static_cast<std::size_t>(mine[begin + j])] = static_cast<std::uint16_t>(j);
      for (std::size_t k = k_begin; k < k_end; ++k) {
        const auto e = static_cast<std::size_t>(node_elements[k]);
        std::uint16_t* offsets = element_offsets.data() + (e * NPE + node_local[k]) * NPE;
        for (int lb = 0; lb < NPE; ++lb) offsets[lb] = offset[static_cast<std::size_t>(element_nodes[e][static_cast<std::size_t>(lb)])];
      }
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t a = 0; a < n; ++a) neighbour_start[a + 1] += neighbour_start[a];
      neighbours.resize(static_cast<std::size_t>(neighbour_start[n]));
    }
    std::copy(mine.begin(), mine.end(), neighbours.begin() + neighbour_start[static_cast<std::size_t>(first)]);
  }
  if (too_many) throw std::length_error("AssemblyPattern: a node with more than 65535 neighbours");
}

}  // namespace

template <int NPE>
void AssemblyPattern<NPE>::build(int n_active_nodes, int block,
                                 const std::vector<std::array<std::int32_t, NPE>>& element_nodes, int storage_range) {
  n_nodes_ = n_active_nodes;
  n_elements_ = static_cast<int>(element_nodes.size());
  const int n_elements = n_elements_;
  connectivity_.reset();  // the previous mesh's arrays go before the new ones are allocated
  auto connectivity = std::make_shared<Connectivity>();
  auto& c = *connectivity;
  // The pattern is rebuilt at every remesh, all of it on the threads (at 207k 3D nodes the
  // build with one list per node and a sort of each node's element nodes was 1.25 s of the
  // 1-thread step's 4.1 s remesh CPU, serial parts included; bench/solver/README.md, session 9).
  node_element_lists<NPE>(n_nodes_, element_nodes, c.node_element_start, c.node_elements, c.node_local);
  neighbour_lists<NPE>(n_nodes_, element_nodes, c.node_element_start, c.node_elements, c.node_local, c.neighbour_start, c.neighbours,
                       c.element_offsets);
  // Storage slots (slot() in the header): each range's elements by their smallest node, then
  // by element (a counting sort: deterministic, O(elements + nodes) per range; the ranges
  // are independent, one per thread at a time).
  if (storage_range > 0 && n_elements > 0) {
    c.storage_range = storage_range;
    c.element_slot.resize(static_cast<std::size_t>(n_elements));
    c.slot_element.resize(static_cast<std::size_t>(n_elements));
    const int ranges = (n_elements - 1) / storage_range + 1;
#pragma omp parallel
    {
      std::vector<int> count;
#pragma omp for schedule(dynamic, 1)
      for (int r = 0; r < ranges; ++r) {
        const int first = r * storage_range;
        const int last = std::min(n_elements, first + storage_range);
        count.assign(static_cast<std::size_t>(n_nodes_) + 1, 0);
        auto smallest = [&](int e) { return *std::min_element(element_nodes[e].begin(), element_nodes[e].end()); };
        for (int e = first; e < last; ++e) ++count[static_cast<std::size_t>(smallest(e)) + 1];
        count[0] = first;
        for (int a = 0; a < n_nodes_; ++a) count[a + 1] += count[a];
        for (int e = first; e < last; ++e) {
          const int s = count[static_cast<std::size_t>(smallest(e))]++;
          c.element_slot[static_cast<std::size_t>(e)] = s;
          c.slot_element[static_cast<std::size_t>(s)] = e;
        }
      }
    }
  }
  // The offsets and the node lists' slots by slot, as the gathers read them (by element, each
  // read of the gathers was a cache miss: bench/solver/README.md, session 9).
  if (!c.element_slot.empty()) {
    std::vector<std::uint16_t> by_slot(c.element_offsets.size());
#pragma omp parallel for schedule(static)
    for (int e = 0; e < n_elements; ++e)
      std::copy_n(c.element_offsets.begin() + static_cast<std::ptrdiff_t>(e) * NPE * NPE, NPE * NPE,
                  by_slot.begin() + static_cast<std::ptrdiff_t>(c.element_slot[static_cast<std::size_t>(e)]) * NPE * NPE);
    c.element_offsets.swap(by_slot);
  }
  c.node_slots.resize(c.node_elements.size());
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < c.node_elements.size(); ++k)
    c.node_slots[k] = c.element_slot.empty() ? c.node_elements[k] : c.element_slot[static_cast<std::size_t>(c.node_elements[k])];
  connectivity_ = std::move(connectivity);
  size_rows(block);
}

template <int NPE>
void AssemblyPattern<NPE>::build(const AssemblyPattern& other, int block) {
  n_nodes_ = other.n_nodes_;
  n_elements_ = other.n_elements_;
  connectivity_ = other.connectivity_;
  size_rows(block);
}

template <int NPE>
void AssemblyPattern<NPE>::size_rows(int block) {
  block_ = block;
  const auto& start = connectivity_->neighbour_start;
  row_start_.assign(static_cast<std::size_t>(n_nodes_) + 1, 0);
  row_length_.assign(static_cast<std::size_t>(n_nodes_), 0);
  for (int a = 0; a < n_nodes_; ++a) {
    row_length_[a] = (start[a + 1] - start[a]) * block_;
    row_start_[a + 1] = row_start_[a] + row_length_[a] * block_;
  }
}

template <int NPE>
SparseMatrix AssemblyPattern<NPE>::make_matrix() const {
  const int n = rows();
  const int nnz = row_start_.empty() ? 0 : row_start_[static_cast<std::size_t>(n_nodes_)];
  SparseMatrix matrix(n, n);
  matrix.resizeNonZeros(nnz);
  int* outer = matrix.outerIndexPtr();
  for (int a = 0; a < n_nodes_; ++a)
    for (int i = 0; i < block_; ++i) outer[a * block_ + i] = row_start_[a] + i * row_length_[a];
  outer[n] = nnz;
  int* inner = matrix.innerIndexPtr();
  if (!connectivity_) return matrix;
  const auto& c = *connectivity_;
  // Rows on the threads: at 207k 3D nodes K holds 30M entries, and its column indices and
  // zeros were 0.43 s of serial writes (and page faults) at every remesh.
  double* values = matrix.valuePtr();
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n_nodes_; ++a) {
    std::fill(values + row_start_[a], values + row_start_[a + 1], 0.0);
    for (int i = 0; i < block_; ++i) {
      int* row = inner + row_start_[a] + i * row_length_[a];
      for (int k = c.neighbour_start[a]; k < c.neighbour_start[a + 1]; ++k)
        for (int j = 0; j < block_; ++j) *row++ = c.neighbours[static_cast<std::size_t>(k)] * block_ + j;
    }
  }
  return matrix;
}

template <int NPE>
int AssemblyPattern<NPE>::position(int node_a, int i, int node_b, int j) const {
  if (!connectivity_) throw std::logic_error("AssemblyPattern: position() before build()");
  const auto& c = *connectivity_;
  const auto begin = c.neighbours.begin() + c.neighbour_start[node_a];
  const auto end = c.neighbours.begin() + c.neighbour_start[node_a + 1];
  const auto it = std::lower_bound(begin, end, node_b);
  if (it == end || *it != node_b || j < 0 || j >= block_) throw std::logic_error("AssemblyPattern: entry outside the pattern");
  return row_start_[node_a] + i * row_length_[node_a] + static_cast<int>(it - begin) * block_ + j;
}

// Rows in chunks taken on demand: a range of elements (sorted storage) touches the nodes of
// one region of the mesh, which a static split by node number gives mostly to one thread
// (measured in bench/solver/README.md, session 8). Each row is summed alone: the split
// does not change the values.
template <int NPE>
int AssemblyPattern<NPE>::gather_chunk() const {
  return std::max(64, n_nodes_ / (16 * std::max(1, omp_get_max_threads())));
}

template <int NPE>
void AssemblyPattern<NPE>::sum_over_elements(const std::vector<double>& per_slot, Vector& per_node) const {
  per_node.resize(n_nodes_);
  if (!connectivity_) return;
  const auto& c = *connectivity_;
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n_nodes_; ++a) {
    double sum = 0.0;
    for (int k = c.node_element_start[a]; k < c.node_element_start[a + 1]; ++k)
      sum += per_slot[static_cast<std::size_t>(c.node_slots[static_cast<std::size_t>(k)])];
    per_node[a] = sum;
  }
}

// Row by row: the rows of node a sum, for each element of a in element order, the
// element's entries of a's rows. Every entry gets its terms in element order, as a serial
// scatter over the elements would add them, so the values are bitwise those of one thread.
template <int NPE>
void AssemblyPattern<NPE>::scatter(const std::vector<double>& element_values, SparseMatrix& matrix) const {
  scatter(element_values.data(), 0, n_elements_, matrix);
}

namespace {

// Index in the packed upper triangle of every (row, column) of the full m x m element
// matrix: the gather reads the lower triangle through the upper one.
template <int M>
constexpr std::array<int, M * M> full_to_packed() {
  std::array<int, M * M> table{};
  for (int r = 0; r < M; ++r)
    for (int c = 0; c < M; ++c) table[r * M + c] = r <= c ? upper_index(M, r, c) : upper_index(M, c, r);
  return table;
}

}  // namespace

// A node's gather list is in element order: the elements of [first, last) are one stretch of it.
// The blocks the scheme uses (1: H, Dim: K) have their own loops, whose bounds and packed
// indices the compiler knows (measured on bench/solver's 3D column at 53k nodes: the gather
// with the block size read at run time was a quarter of the 1-thread step); the additions are
// the same in the same order, so the values are bitwise those of the generic loop.
template <int NPE>
void AssemblyPattern<NPE>::scatter(const double* element_values, int first, int last, SparseMatrix& matrix) const {
  if (block_ == 1) return gather<1>(element_values, first, last, matrix);
  if (block_ == NPE - 1) return gather<NPE - 1>(element_values, first, last, matrix);
  return gather<0>(element_values, first, last, matrix);
}

template <int NPE>
template <int Block>
void AssemblyPattern<NPE>::gather(const double* element_values, int first, int last, SparseMatrix& matrix) const {
  double* values = matrix.valuePtr();
  const int block = Block > 0 ? Block : block_;
  const int m = NPE * block;
  const int packed = upper_size(m);
  static constexpr auto table = full_to_packed<NPE * (Block > 0 ? Block : 1)>();
  if (!connectivity_) return;
  const int range = connectivity_->storage_range;
  const bool whole = first == 0 && last == n_elements_;
  if (range > 0 && !whole && (first % range != 0 || last != std::min(n_elements_, first + range)))
    throw std::logic_error("AssemblyPattern::scatter: a range other than the storage ranges");
  const auto& node_elements = connectivity_->node_elements;
  const auto& node_element_start = connectivity_->node_element_start;
  const auto& node_local = connectivity_->node_local;
  const auto& element_offsets = connectivity_->element_offsets;
  const auto& node_slots = connectivity_->node_slots;
  const int chunk = gather_chunk();
#pragma omp parallel for schedule(dynamic, chunk)
  for (int a = 0; a < n_nodes_; ++a) {
    const int first_row = row_start_[a];
    const int row_length = row_length_[a];
    if (first == 0) std::fill(values + first_row, values + first_row + row_length * block, 0.0);
    const auto list_begin = node_elements.begin() + node_element_start[a];
    const auto list_end = node_elements.begin() + node_element_start[a + 1];
    for (auto it = std::lower_bound(list_begin, list_end, first); it != list_end && *it < last; ++it) {
      const auto k = static_cast<std::size_t>(it - node_elements.begin());
      const int s = node_slots[k];
      const int la = node_local[k];
      const double* ke = element_values + static_cast<std::size_t>(s - first) * packed;
      const std::uint16_t* offsets = element_offsets.data() + (static_cast<std::size_t>(s) * NPE + la) * NPE;
      for (int i = 0; i < block; ++i) {
        const int r = la * block + i;
        double* row = values + first_row + i * row_length;
        if constexpr (Block > 0) {
          const int* packed_index = table.data() + r * m;
          for (int lb = 0; lb < NPE; ++lb) {
            double* entries = row + offsets[lb] * Block;
            for (int j = 0; j < Block; ++j) entries[j] += ke[packed_index[lb * Block + j]];
          }
        } else {
          for (int lb = 0; lb < NPE; ++lb)
            for (int j = 0; j < block; ++j) {
              const int c = lb * block + j;
              row[offsets[lb] * block + j] += ke[r <= c ? upper_index(m, r, c) : upper_index(m, c, r)];
            }
        }
      }
    }
  }
}

template <int NPE>
void AssemblyPattern<NPE>::scatter(const std::vector<double>& element_values, Vector& vector) const {
  const int m = element_matrix_size();
  vector.resize(rows());
  if (!connectivity_) return;
  const auto& c = *connectivity_;
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n_nodes_; ++a)
    for (int i = 0; i < block_; ++i) {
      double sum = 0.0;
      for (int k = c.node_element_start[a]; k < c.node_element_start[a + 1]; ++k) {
        sum += element_values[static_cast<std::size_t>(c.node_slots[k]) * m + c.node_local[k] * block_ + i];
      }
      vector[a * block_ + i] = sum;
    }
}

template class AssemblyPattern<3>;
template class AssemblyPattern<4>;

}  // namespace slidewave::solver::linalg
