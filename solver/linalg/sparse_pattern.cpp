#include "solver/linalg/sparse_pattern.hpp"

#include <omp.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace slidewave::solver::linalg {

template <int NPE>
void AssemblyPattern<NPE>::build(int n_active_nodes, int block,
                                 const std::vector<std::array<std::int32_t, NPE>>& element_nodes, int storage_range) {
  n_nodes_ = n_active_nodes;
  n_elements_ = static_cast<int>(element_nodes.size());
  const int n_elements = n_elements_;
  connectivity_.reset();  // the previous mesh's arrays go before the new ones are allocated
  auto connectivity = std::make_shared<Connectivity>();
  auto& c = *connectivity;

  // Node -> elements (CSR), then each node's neighbours: the union of its elements' nodes.
  auto& node_element_start = c.node_element_start;
  auto& node_elements = c.node_elements;
  node_element_start.assign(static_cast<std::size_t>(n_nodes_) + 1, 0);
  for (const auto& element : element_nodes)
    for (int node : element) ++node_element_start[static_cast<std::size_t>(node) + 1];
  for (int a = 0; a < n_nodes_; ++a) node_element_start[a + 1] += node_element_start[a];
  node_elements.resize(static_cast<std::size_t>(node_element_start[n_nodes_]));
  c.node_local.resize(node_elements.size());
  {
    std::vector<int> fill(node_element_start.begin(), node_element_start.end() - 1);
    for (int e = 0; e < n_elements; ++e)
      for (int la = 0; la < NPE; ++la) {
        const int k = fill[element_nodes[e][la]]++;
        node_elements[k] = e;
        c.node_local[k] = static_cast<std::uint8_t>(la);
      }
  }
  std::vector<std::vector<std::int32_t>> neighbours(static_cast<std::size_t>(n_nodes_));
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n_nodes_; ++a) {
    auto& list = neighbours[a];
    for (int k = node_element_start[a]; k < node_element_start[a + 1]; ++k)
      for (int node : element_nodes[node_elements[k]]) list.push_back(node);
    if (list.empty()) list.push_back(a);  // an unconnected node keeps its diagonal
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }

  c.neighbour_start.assign(static_cast<std::size_t>(n_nodes_) + 1, 0);
  for (int a = 0; a < n_nodes_; ++a) {
    if (neighbours[a].size() > std::numeric_limits<std::uint16_t>::max())
      throw std::length_error("AssemblyPattern: a node with more than 65535 neighbours");
    c.neighbour_start[a + 1] = c.neighbour_start[a] + static_cast<int>(neighbours[a].size());
  }
  c.neighbours.resize(static_cast<std::size_t>(c.neighbour_start[n_nodes_]));
  for (int a = 0; a < n_nodes_; ++a) std::copy(neighbours[a].begin(), neighbours[a].end(), c.neighbours.begin() + c.neighbour_start[a]);

  c.element_offsets.resize(static_cast<std::size_t>(n_elements) * NPE * NPE);
#pragma omp parallel for schedule(static)
  for (int e = 0; e < n_elements; ++e) {
    for (int la = 0; la < NPE; ++la) {
      const auto& list = neighbours[element_nodes[e][la]];
      for (int lb = 0; lb < NPE; ++lb) {
        const auto it = std::lower_bound(list.begin(), list.end(), element_nodes[e][lb]);
        c.element_offsets[(static_cast<std::size_t>(e) * NPE + la) * NPE + lb] = static_cast<std::uint16_t>(it - list.begin());
      }
    }
  }
  // Storage slots (slot() in the header): each range's elements by their smallest node, then
  // by element (a counting sort: deterministic, O(elements + nodes) per range).
  if (storage_range > 0 && n_elements > 0) {
    c.storage_range = storage_range;
    c.element_slot.resize(static_cast<std::size_t>(n_elements));
    c.slot_element.resize(static_cast<std::size_t>(n_elements));
    std::vector<int> count;
    for (int first = 0; first < n_elements; first += storage_range) {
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
  for (int a = 0; a < n_nodes_; ++a)
    for (int i = 0; i < block_; ++i) {
      int* row = inner + row_start_[a] + i * row_length_[a];
      for (int k = c.neighbour_start[a]; k < c.neighbour_start[a + 1]; ++k)
        for (int j = 0; j < block_; ++j) *row++ = c.neighbours[static_cast<std::size_t>(k)] * block_ + j;
    }
  std::fill(matrix.valuePtr(), matrix.valuePtr() + nnz, 0.0);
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
  const std::int32_t* slots = sorted_storage() ? connectivity_->element_slot.data() : nullptr;
  // Rows in chunks taken on demand: a range of elements (sorted storage) touches the nodes of
  // one region of the mesh, which a static split by node number gives mostly to one thread
  // (measured in bench/solver/README.md, session 8). Each row is summed alone: the split
  // does not change the values.
  const int chunk = std::max(64, n_nodes_ / (16 * std::max(1, omp_get_max_threads())));
#pragma omp parallel for schedule(dynamic, chunk)
  for (int a = 0; a < n_nodes_; ++a) {
    const int first_row = row_start_[a];
    const int row_length = row_length_[a];
    if (first == 0) std::fill(values + first_row, values + first_row + row_length * block, 0.0);
    const auto list_begin = node_elements.begin() + node_element_start[a];
    const auto list_end = node_elements.begin() + node_element_start[a + 1];
    for (auto it = std::lower_bound(list_begin, list_end, first); it != list_end && *it < last; ++it) {
      const auto k = static_cast<std::size_t>(it - node_elements.begin());
      const int e = *it;
      const int la = node_local[k];
      const double* ke = element_values + static_cast<std::size_t>((slots ? slots[e] : e) - first) * packed;
      const std::uint16_t* offsets = element_offsets.data() + (static_cast<std::size_t>(e) * NPE + la) * NPE;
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
  const std::int32_t* slots = sorted_storage() ? c.element_slot.data() : nullptr;
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n_nodes_; ++a)
    for (int i = 0; i < block_; ++i) {
      double sum = 0.0;
      for (int k = c.node_element_start[a]; k < c.node_element_start[a + 1]; ++k) {
        const int e = c.node_elements[k];
        sum += element_values[static_cast<std::size_t>(slots ? slots[e] : e) * m + c.node_local[k] * block_ + i];
      }
      vector[a * block_ + i] = sum;
    }
}

template class AssemblyPattern<3>;
template class AssemblyPattern<4>;

}  // namespace slidewave::solver::linalg
