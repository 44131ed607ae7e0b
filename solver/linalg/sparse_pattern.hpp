// Sparsity pattern and deterministic assembly of nodal finite-element matrices.
//
// The PFEM mesh changes every step, but within a step the momentum matrix K and the
// pressure matrix H are reassembled every nonlinear iteration on the same connectivity.
// The pattern (and the position of every element entry in the matrix values) is
// therefore built once per mesh, and each assembly only writes numbers:
//   1. element matrices are computed in parallel (OpenMP) into per-element storage
//      (upper triangle only: K and H are symmetric);
//   2. each matrix row gathers them from the elements of its node, in element order, so
//      that every entry is summed in the same order whatever the thread count (the order
//      of a serial scatter in element order: the results are those of one thread).
// Matrices are row-major and store both triangles: Eigen's CG then runs its sparse
// matrix-vector products on all threads, and CHOLMOD reads the same arrays.
#pragma once

#include <Eigen/Sparse>

#include <array>
#include <cstdint>
#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

namespace slidewave::solver::linalg {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
using Vector = Eigen::VectorXd;

// Number of entries of the upper triangle (diagonal included) of an n x n matrix.
constexpr int upper_size(int n) { return n * (n + 1) / 2; }
// Index of (i, j), i <= j, in the packed upper triangle (row by row).
constexpr int upper_index(int n, int i, int j) { return i * n - i * (i - 1) / 2 + (j - i); }

// Pattern of a matrix with `block` unknowns per active node; element e couples the
// active nodes element_nodes[e] (indices into the active numbering, 0..n_active-1).
template <int NodesPerElement>
class AssemblyPattern {
 public:
  static constexpr int nodes_per_element = NodesPerElement;

  // storage_range > 0: element values are stored by slot, not by element (see slot()).
  void build(int n_active_nodes, int block,
             const std::vector<std::array<std::int32_t, NodesPerElement>>& element_nodes, int storage_range = 0);
  // The pattern of the same elements with `block` unknowns per node: the connectivity
  // (neighbours, gather lists, element offsets: all but the row sizes) is shared with
  // `other`, not built again. The scheme's K and H are one mesh with Dim and 1 unknowns per
  // node (measured at 53k 3D nodes: the second build was 2.5% of a 1-thread step, and the
  // shared arrays are ~0.35 kB per node).
  void build(const AssemblyPattern& other, int block);

  int block() const { return block_; }
  int rows() const { return n_nodes_ * block_; }
  int element_count() const { return n_elements_; }
  int element_matrix_size() const { return NodesPerElement * block_; }
  int element_upper_size() const { return upper_size(element_matrix_size()); }

  // A matrix with this pattern and zero values.
  SparseMatrix make_matrix() const;

  // values: element_count() x element_upper_size() packed upper triangles, element e's at
  // slot(e). Overwrites the values of `matrix` (which must come from make_matrix()).
  void scatter(const std::vector<double>& element_values, SparseMatrix& matrix) const;
  // The same a range of elements at a time: `values` holds the packed matrices of elements
  // first..last-1, element e's at slot(e) - first (with sorted storage the range must be one
  // of the storage ranges, or all elements). The range starting at 0 overwrites the values of `matrix`, later ones add
  // to them. Ranges given in element order and covering all elements make every entry the
  // sum of its terms in element order, bitwise what scatter() gives: the element matrices
  // of one range at a time need be stored (memory, two_step_scheme.cpp).
  void scatter(const double* values, int first, int last, SparseMatrix& matrix) const;
  // The same for vectors: element_values holds element_matrix_size() entries per element
  // (block entries per element node, in element node order), element e's at slot(e);
  // `vector` is resized to rows().
  void scatter(const std::vector<double>& element_values, Vector& vector) const;

  // The gather of a matrix whose element values are computed as it goes instead of stored,
  // for block == Block: strip(s, la, out) writes the Block rows of the matrix of the element
  // in slot s (slot(), element_at()) that belong to its local node la, out[i * NodesPerElement * Block + lb * Block + j] (row i of
  // the node, column j of local node lb), both triangles. Every entry sums its elements' terms
  // in element order, as scatter() does: with the values scatter() would read, bitwise its
  // result. Why: K's element matrices are 78 doubles per tetrahedron, read back four times
  // by the gather, which waited on memory for them (bench/solver/README.md, session 9); the
  // values they come from are 16 (the geometry and two moduli).
  template <int Block, typename Strip>
  void gather_strips(SparseMatrix& matrix, const Strip& strip) const;

  // Each node's sum of the values of its elements, in element order (per_slot: element e's
  // value at slot(e)): what a serial loop over the elements adding to their nodes gives, bitwise.
  void sum_over_elements(const std::vector<double>& per_slot, Vector& per_node) const;

  // Where the values of element e are stored (the scatters read them there): with a storage
  // range R > 0 at build(), the elements of each range [kR, (k+1)R) (in element order) take
  // the slots of that range sorted by their smallest node, so that the gather, which runs
  // over the nodes in order, reads them nearly in sequence; without, slot(e) = e. Why: the
  // remesher's element order is unrelated to the node order (at 11k 3D nodes a node's
  // elements spanned half the element array, median), and the gather waited on memory for
  // them (bench/solver/README.md, session 7). The sums stay in element order: the values are
  // bitwise those of the unsorted storage.
  int slot(int element) const {
    return sorted_storage() ? connectivity_->element_slot[static_cast<std::size_t>(element)] : element;
  }
  // The element stored in a slot (the inverse of slot()).
  int element_at(int slot) const {
    return sorted_storage() ? connectivity_->slot_element[static_cast<std::size_t>(slot)] : slot;
  }

  // Position in matrix.valuePtr() of the entry (row of node a, component i; column of
  // node b, component j), for nodes a, b adjacent in the pattern.
  int position(int node_a, int i, int node_b, int j) const;

 private:
  // scatter() for Block unknowns per node (0: block_, read at run time).
  template <int Block>
  void gather(const double* values, int first, int last, SparseMatrix& matrix) const;

  // Storage per node and per element, not per matrix entry (the matrix holds its own
  // column indices): at 11k 3D nodes the per-entry column copy and 32-bit offsets of the
  // momentum pattern took 9.5 MB of the 3D step's ~120 MB (bench/solver/README.md).
  struct Connectivity {
    // Each node's neighbours (itself included), sorted: node a's rows hold their columns in
    // this order, `block` columns per neighbour.
    std::vector<int> neighbour_start;
    std::vector<std::int32_t> neighbours;
    // For element e and local pair (a, b): index of node b among node a's neighbours (the
    // same for all components, since a node's rows share one pattern).
    std::vector<std::uint16_t> element_offsets;  // element_count x NodesPerElement^2, by slot
    // Node -> (element, local index of the node in it), in element order: the gather lists.
    std::vector<int> node_element_start;
    std::vector<std::int32_t> node_elements;
    std::vector<std::uint8_t> node_local;
    // The slot of each element of those lists: what the gathers read is by slot, near the
    // node's other elements (by element it was a cache miss each: session 9).
    std::vector<std::int32_t> node_slots;
    // slot() and element_at(); empty: the identity.
    std::vector<std::int32_t> element_slot, slot_element;
    int storage_range = 0;
  };
  int gather_chunk() const;
  bool sorted_storage() const { return connectivity_ && !connectivity_->element_slot.empty(); }
  void size_rows(int block);

  int n_nodes_ = 0;
  int n_elements_ = 0;
  int block_ = 1;
  std::vector<int> row_start_;       // CSR of the block rows: start of node a's first row
  std::vector<int> row_length_;      // entries per row of node a (same for its `block` rows)
  std::shared_ptr<const Connectivity> connectivity_;
};

template <int NPE>
template <int Block, typename Strip>
void AssemblyPattern<NPE>::gather_strips(SparseMatrix& matrix, const Strip& strip) const {
  if (!connectivity_) return;
  if (Block != block_) throw std::logic_error("AssemblyPattern::gather_strips: block size of another pattern");
  double* values = matrix.valuePtr();
  const auto& c = *connectivity_;
  const int chunk = gather_chunk();
#pragma omp parallel for schedule(dynamic, chunk)
  for (int a = 0; a < n_nodes_; ++a) {
    const int first_row = row_start_[a];
    const int row_length = row_length_[a];
    std::fill(values + first_row, values + first_row + row_length * Block, 0.0);
    double out[Block * NPE * Block];
    for (int k = c.node_element_start[a]; k < c.node_element_start[a + 1]; ++k) {
      const int s = c.node_slots[static_cast<std::size_t>(k)];
      const int la = c.node_local[static_cast<std::size_t>(k)];
      strip(s, la, out);
      const std::uint16_t* offsets = c.element_offsets.data() + (static_cast<std::size_t>(s) * NPE + la) * NPE;
      for (int i = 0; i < Block; ++i) {
        double* row = values + first_row + i * row_length;
        for (int lb = 0; lb < NPE; ++lb) {
          double* entries = row + offsets[lb] * Block;
          for (int j = 0; j < Block; ++j) entries[j] += out[(i * NPE + lb) * Block + j];
        }
      }
    }
  }
}

}  // namespace slidewave::solver::linalg
