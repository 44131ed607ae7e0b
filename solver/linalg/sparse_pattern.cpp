#include "solver/linalg/sparse_pattern.hpp"

#include <algorithm>
#include <stdexcept>

namespace slidewave::solver::linalg {

template <int NPE>
void AssemblyPattern<NPE>::build(int n_active_nodes, int block,
                                 const std::vector<std::array<std::int32_t, NPE>>& element_nodes) {
  n_nodes_ = n_active_nodes;
  block_ = block;
  element_nodes_ = element_nodes;
  const int n_elements = static_cast<int>(element_nodes.size());

  // Node -> elements (CSR), then each node's neighbours: the union of its elements' nodes.
  std::vector<int> node_element_start(static_cast<std::size_t>(n_nodes_) + 1, 0);
  for (const auto& element : element_nodes)
    for (int node : element) ++node_element_start[static_cast<std::size_t>(node) + 1];
  for (int a = 0; a < n_nodes_; ++a) node_element_start[a + 1] += node_element_start[a];
  std::vector<int> node_elements(static_cast<std::size_t>(node_element_start[n_nodes_]));
  {
    std::vector<int> fill(node_element_start.begin(), node_element_start.end() - 1);
    for (int e = 0; e < n_elements; ++e)
      for (int node : element_nodes[e]) node_elements[fill[node]++] = e;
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

  row_start_.assign(static_cast<std::size_t>(n_nodes_) + 1, 0);
  row_length_.assign(static_cast<std::size_t>(n_nodes_), 0);
  for (int a = 0; a < n_nodes_; ++a) {
    row_length_[a] = static_cast<int>(neighbours[a].size()) * block_;
    row_start_[a + 1] = row_start_[a] + row_length_[a] * block_;
  }
  columns_.resize(static_cast<std::size_t>(row_start_[n_nodes_]));
#pragma omp parallel for schedule(static)
  for (int a = 0; a < n_nodes_; ++a) {
    for (int i = 0; i < block_; ++i) {
      std::int32_t* row = columns_.data() + row_start_[a] + i * row_length_[a];
      int k = 0;
      for (int b : neighbours[a])
        for (int j = 0; j < block_; ++j) row[k++] = b * block_ + j;
    }
  }

  element_offsets_.resize(static_cast<std::size_t>(n_elements) * NPE * NPE);
#pragma omp parallel for schedule(static)
  for (int e = 0; e < n_elements; ++e) {
    for (int la = 0; la < NPE; ++la) {
      const auto& list = neighbours[element_nodes[e][la]];
      for (int lb = 0; lb < NPE; ++lb) {
        const auto it = std::lower_bound(list.begin(), list.end(), element_nodes[e][lb]);
        element_offsets_[(static_cast<std::size_t>(e) * NPE + la) * NPE + lb] =
            static_cast<std::int32_t>(it - list.begin()) * block_;
      }
    }
  }
}

template <int NPE>
SparseMatrix AssemblyPattern<NPE>::make_matrix() const {
  const int n = rows();
  const int nnz = row_start_[n_nodes_];
  SparseMatrix matrix(n, n);
  matrix.resizeNonZeros(nnz);
  int* outer = matrix.outerIndexPtr();
  for (int a = 0; a < n_nodes_; ++a)
    for (int i = 0; i < block_; ++i) outer[a * block_ + i] = row_start_[a] + i * row_length_[a];
  outer[n] = nnz;
  std::copy(columns_.begin(), columns_.end(), matrix.innerIndexPtr());
  std::fill(matrix.valuePtr(), matrix.valuePtr() + nnz, 0.0);
  return matrix;
}

template <int NPE>
int AssemblyPattern<NPE>::position(int node_a, int i, int node_b, int j) const {
  const auto begin = columns_.begin() + row_start_[node_a] + i * row_length_[node_a];
  const auto end = begin + row_length_[node_a];
  const auto it = std::lower_bound(begin, end, node_b * block_ + j);
  if (it == end || *it != node_b * block_ + j) throw std::logic_error("AssemblyPattern: entry outside the pattern");
  return static_cast<int>(it - columns_.begin());
}

template <int NPE>
void AssemblyPattern<NPE>::scatter(const std::vector<double>& element_values, SparseMatrix& matrix) const {
  double* values = matrix.valuePtr();
  std::fill(values, values + matrix.nonZeros(), 0.0);
  const int m = element_matrix_size();
  const int packed = element_upper_size();
  const int n_elements = element_count();
  for (int e = 0; e < n_elements; ++e) {
    const double* ke = element_values.data() + static_cast<std::size_t>(e) * packed;
    const std::int32_t* offsets = element_offsets_.data() + static_cast<std::size_t>(e) * NPE * NPE;
    const auto& nodes = element_nodes_[e];
    for (int r = 0; r < m; ++r) {
      const int la = r / block_, i = r % block_;
      const int row_begin = row_start_[nodes[la]] + i * row_length_[nodes[la]];
      for (int c = r; c < m; ++c) {
        const int lb = c / block_, j = c % block_;
        const double value = ke[upper_index(m, r, c)];
        values[row_begin + offsets[la * NPE + lb] + j] += value;
        if (c != r) {
          const int row_c = row_start_[nodes[lb]] + j * row_length_[nodes[lb]];
          values[row_c + offsets[lb * NPE + la] + i] += value;
        }
      }
    }
  }
}

template class AssemblyPattern<3>;
template class AssemblyPattern<4>;

}  // namespace slidewave::solver::linalg
