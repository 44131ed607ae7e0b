#include "solver/linalg/amg.hpp"

#include "solver/linalg/parallel_sparse.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace slidewave::solver::linalg {
namespace {

// Strong couplings between nodes: s_ab = |A_ab| (Frobenius norm of the block) is strong when
// s_ab > threshold sqrt(s_aa s_bb). CSR over nodes, the node itself excluded.
struct NodeGraph {
  std::vector<int> start;
  std::vector<int> neighbours;
  std::vector<double> strength;  // s_ab^2 / (s_aa s_bb), to pick the strongest
};

// Node rows computed by one block of nodes: CSR relative to the block's first node.
struct NodeRows {
  std::vector<int> start{0};
  std::vector<int> columns;
  std::vector<double> values;
};

// Each node's row of the block norms (phase 1) and of the strong graph (phase 2) depends on
// that node's matrix rows alone (and, in phase 2, on every node's diagonal): blocks of nodes
// run on all threads into their own arrays, joined in node order, so the graph is the
// serial one whatever the thread count.
NodeGraph strong_couplings(const SparseMatrix& A, int block, double threshold) {
  const int n = static_cast<int>(A.rows()) / block;
  const int blocks = A.rows() < parallel_sparse_min_rows ? 1 : std::max(1, omp_get_max_threads());
  const auto first_node = [&](int k) { return static_cast<int>(static_cast<long long>(n) * k / blocks); };
  std::vector<NodeRows> norms(static_cast<std::size_t>(blocks)), strong(static_cast<std::size_t>(blocks));
  std::vector<double> diagonal(static_cast<std::size_t>(n), 0.0);
  const double threshold2 = threshold * threshold;
#pragma omp parallel if (blocks > 1)
  {
    // Phase 1: node-level squared block norms, a's entries with node b summed; marker[b]
    // is the last node whose row met b, slot[b] where its sum is.
#pragma omp for schedule(static, 1)
    for (int k = 0; k < blocks; ++k) {
      NodeRows& mine = norms[static_cast<std::size_t>(k)];
      std::vector<int> marker(static_cast<std::size_t>(n), -1), slot(static_cast<std::size_t>(n), 0);
      const int first = first_node(k), last = first_node(k + 1);
      if (A.isCompressed()) {
        const auto entries = static_cast<std::size_t>(A.outerIndexPtr()[last * block] - A.outerIndexPtr()[first * block]);
        mine.columns.reserve(entries / static_cast<std::size_t>(block * block) + 1);
        mine.values.reserve(mine.columns.capacity());
      }
      for (int a = first; a < last; ++a) {
        for (int r = a * block; r < (a + 1) * block; ++r)
          for (SparseMatrix::InnerIterator it(A, r); it; ++it) {
            const int b = static_cast<int>(it.col()) / block;
            if (marker[b] != a) {
              marker[b] = a;
              slot[b] = static_cast<int>(mine.columns.size());
              mine.columns.push_back(b);
              mine.values.push_back(0.0);
            }
            mine.values[static_cast<std::size_t>(slot[b])] += it.value() * it.value();
          }
        if (marker[a] == a) diagonal[a] = std::sqrt(mine.values[static_cast<std::size_t>(slot[a])]);
        mine.start.push_back(static_cast<int>(mine.columns.size()));
      }
    }
    // Phase 2 (after the implicit barrier: every diagonal is known): the strong couplings.
#pragma omp for schedule(static, 1)
    for (int k = 0; k < blocks; ++k) {
      const NodeRows& in = norms[static_cast<std::size_t>(k)];
      NodeRows& out = strong[static_cast<std::size_t>(k)];
      const int first = first_node(k), last = first_node(k + 1);
      out.columns.reserve(in.columns.size());
      out.values.reserve(in.columns.size());
      for (int a = first; a < last; ++a) {
        for (int j = in.start[static_cast<std::size_t>(a - first)]; j < in.start[static_cast<std::size_t>(a - first) + 1]; ++j) {
          const int b = in.columns[static_cast<std::size_t>(j)];
          const double scale = diagonal[a] * diagonal[b];
          if (b == a || !(scale > 0.0)) continue;
          const double relative = in.values[static_cast<std::size_t>(j)] / scale;
          if (relative > threshold2) {
            out.columns.push_back(b);
            out.values.push_back(relative);
          }
        }
        out.start.push_back(static_cast<int>(out.columns.size()));
      }
    }
  }
  NodeGraph graph;
  if (blocks == 1) {
    graph.start = std::move(strong.front().start);
    graph.neighbours = std::move(strong.front().columns);
    graph.strength = std::move(strong.front().values);
    return graph;
  }
  graph.start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int k = 0; k < blocks; ++k) {
    const NodeRows& part = strong[static_cast<std::size_t>(k)];
    const int base = static_cast<int>(graph.neighbours.size());
    const int first = first_node(k);
    for (std::size_t a = 1; a < part.start.size(); ++a) graph.start[static_cast<std::size_t>(first) + a] = base + part.start[a];
    graph.neighbours.insert(graph.neighbours.end(), part.columns.begin(), part.columns.end());
    graph.strength.insert(graph.strength.end(), part.values.begin(), part.values.end());
  }
  return graph;
}

// Greedy aggregation in node order (Vanek et al.): 1. a node whose strong neighbours are all
// free seeds an aggregate with them; 2. the nodes left join the aggregate of their strongest
// neighbour from pass 1; 3. what is still left aggregates with its free neighbours, except,
// without `keep_isolated`, a node with no strong neighbour: it stays out of every aggregate
// (-1), its error left to the smoother (AmgSettings::aggregate_isolated).
// Returns node -> aggregate; `count` receives the number of aggregates.
std::vector<int> aggregate(const NodeGraph& graph, bool keep_isolated, int& count) {
  const int n = static_cast<int>(graph.start.size()) - 1;
  std::vector<int> owner(static_cast<std::size_t>(n), -1);
  count = 0;
  for (int a = 0; a < n; ++a) {
    if (owner[a] >= 0) continue;
    bool all_free = true;
    for (int k = graph.start[a]; k < graph.start[a + 1] && all_free; ++k)
      all_free = owner[static_cast<std::size_t>(graph.neighbours[static_cast<std::size_t>(k)])] < 0;
    if (!all_free || graph.start[a] == graph.start[a + 1]) continue;
    owner[a] = count;
    for (int k = graph.start[a]; k < graph.start[a + 1]; ++k) owner[static_cast<std::size_t>(graph.neighbours[k])] = count;
    ++count;
  }
  const std::vector<int> first_pass = owner;
  for (int a = 0; a < n; ++a) {
    if (owner[a] >= 0) continue;
    double best = 0.0;
    for (int k = graph.start[a]; k < graph.start[a + 1]; ++k) {
      const int b = graph.neighbours[static_cast<std::size_t>(k)];
      if (first_pass[b] >= 0 && graph.strength[static_cast<std::size_t>(k)] > best) {
        best = graph.strength[static_cast<std::size_t>(k)];
        owner[a] = first_pass[b];
      }
    }
  }
  for (int a = 0; a < n; ++a) {
    if (owner[a] >= 0) continue;
    if (!keep_isolated && graph.start[a] == graph.start[a + 1]) continue;
    owner[a] = count;
    for (int k = graph.start[a]; k < graph.start[a + 1]; ++k) {
      const int b = graph.neighbours[static_cast<std::size_t>(k)];
      if (owner[b] < 0) owner[b] = count;
    }
    ++count;
  }
  return owner;
}

// Tentative prolongator: component i of node a -> component i of its aggregate, scaled so
// that each column has unit norm (the constant near-null-space vector, orthonormalized); a
// node of no aggregate (-1) has a zero row.
SparseMatrix tentative_prolongator(const std::vector<int>& owner, int count, int block) {
  std::vector<int> size(static_cast<std::size_t>(count), 0);
  for (int agg : owner)
    if (agg >= 0) ++size[static_cast<std::size_t>(agg)];
  const int n = static_cast<int>(owner.size());
  SparseMatrix T(n * block, count * block);
  T.reserve(Eigen::VectorXi::Constant(n * block, 1));
  for (int a = 0; a < n; ++a)
    for (int i = 0; i < block && owner[a] >= 0; ++i)
      T.insert(a * block + i, owner[a] * block + i) = 1.0 / std::sqrt(static_cast<double>(size[owner[a]]));
  T.makeCompressed();
  return T;
}

// Upper bound of the largest eigenvalue of D^-1 A: its largest absolute row sum (Gershgorin).
// A power iteration underestimated it on K (wide spectrum, 12 steps): the Chebyshev smoother
// then amplifies the modes above its interval, and CG needed 802 iterations to 1e-3 on the
// 10k-node K where this bound gives 48 (Jacobi-CG: 172; bench/solver/README.md).
// Rows on all threads: each row's sum in its own order, and the maximum is the same in any
// order, so the bound is bitwise that of a serial loop (it runs at every nonlinear iteration
// with a kept hierarchy: update_finest).
double largest_eigenvalue(const SparseMatrix& A, const Vector& inverse_diagonal) {
  double bound = 0.0;
  const int rows = static_cast<int>(A.rows());
#pragma omp parallel for schedule(static) reduction(max : bound)
  for (int r = 0; r < rows; ++r) {
    double sum = 0.0;
    for (SparseMatrix::InnerIterator it(A, r); it; ++it) sum += std::abs(it.value());
    bound = std::max(bound, sum * inverse_diagonal[r]);
  }
  return bound > 0.0 ? bound : 1.0;
}

// Row i of A x, summed in storage order from 0 (as Eigen's product and multiply()).
double row_times(const SparseMatrix& A, const Vector& x, int i) {
  double sum = 0.0;
  for (SparseMatrix::InnerIterator it(A, i); it; ++it) sum += it.value() * x[it.index()];
  return sum;
}

}  // namespace

const SparseMatrix& SmoothedAggregationAmg::op(const Level& level) { return level.A ? *level.A : level.coarse; }

void SmoothedAggregationAmg::prepare_smoother(Level& level) {
  const SparseMatrix& A = op(level);
  // The diagonal of each row found in that row (Eigen's A.diagonal() is serial), on all threads.
  const int rows = static_cast<int>(A.rows());
  level.inverse_diagonal.resize(rows);
#pragma omp parallel for schedule(static) if (rows >= parallel_sparse_min_rows)
  for (int i = 0; i < rows; ++i) {
    double d = 0.0;
    for (SparseMatrix::InnerIterator it(A, i); it; ++it)
      if (it.col() == i) d = it.value();
    level.inverse_diagonal[i] = d > 0.0 ? 1.0 / d : 1.0;
  }
  level.lambda_max = largest_eigenvalue(A, level.inverse_diagonal);
}

void SmoothedAggregationAmg::setup(const SparseMatrix& matrix, const AmgSettings& settings) {
  if (settings.block < 1 || matrix.rows() % settings.block != 0)
    throw std::invalid_argument("SmoothedAggregationAmg: rows not a multiple of the block size");
  settings_ = settings;
  levels_.clear();
  levels_.emplace_back();
  levels_.front().A = &matrix;
  double threshold = settings.strength_threshold;
  const int block = settings.block;
  for (;;) {
    prepare_smoother(levels_.back());
    const SparseMatrix& A = op(levels_.back());
    if (A.rows() <= settings.coarsest_unknowns || static_cast<int>(levels_.size()) >= settings.max_levels) break;
    int count = 0;
    const auto owner = aggregate(strong_couplings(A, block, threshold), settings.aggregate_isolated, count);
    if (count == 0 || count * block > 0.8 * static_cast<double>(A.rows())) break;  // nothing to coarsen, or stalled
    const SparseMatrix T = tentative_prolongator(owner, count, block);
    // P = (I - omega D^-1 A) T, omega = 4 / (3 lambda_max): damps the high-frequency part
    // of the tentative basis functions (the "smoothed" of smoothed aggregation).
    // The products on all threads, bitwise the serial ones (parallel_sparse.hpp).
    const double omega = 4.0 / (3.0 * levels_.back().lambda_max);
    const SparseMatrix AT = parallel_product(A, T);
    Level& fine = levels_.back();
    const Vector scaling = omega * fine.inverse_diagonal;
    fine.P = by_row_blocks(T.rows(), T.cols(), [&](Eigen::Index first, Eigen::Index count) -> SparseMatrix {
      if (count == T.rows()) return T - SparseMatrix(scaling.asDiagonal() * AT);
      return T.middleRows(first, count) - SparseMatrix(scaling.segment(first, count).asDiagonal() * AT.middleRows(first, count));
    });
    fine.R = parallel_transpose(fine.P);
    Level next;
    next.coarse = parallel_product(fine.R, parallel_product(A, fine.P));
    levels_.push_back(std::move(next));
    threshold *= 0.5;  // coarse operators are denser: keep their aggregates from shrinking
  }
  const SparseMatrix& coarsest = op(levels_.back());
  dense_coarsest_ = coarsest.rows() <= 4 * settings.coarsest_unknowns;
  if (dense_coarsest_) coarsest_.compute(Eigen::MatrixXd(coarsest));
}

void SmoothedAggregationAmg::update_finest(const SparseMatrix& matrix) {
  if (levels_.empty()) throw std::logic_error("SmoothedAggregationAmg::update_finest before setup");
  levels_.front().A = &matrix;
  // The smoother must follow the new diagonal (cheap); the coarse levels stay.
  prepare_smoother(levels_.front());
}

double SmoothedAggregationAmg::operator_complexity() const {
  if (levels_.empty()) return 0.0;
  double total = 0.0;
  for (const auto& level : levels_) total += static_cast<double>(op(level).nonZeros());
  return total / static_cast<double>(op(levels_.front()).nonZeros());
}

// Chebyshev iteration on A x = b with the Jacobi preconditioner over the eigenvalue interval
// [lambda_max / range, lambda_max] of D^-1 A (Saad, Iterative Methods, Alg. 12.1).
// Each step is one pass over the rows, on all threads when the matrix is large
// (parallel_matvec_min_nonzeros): x += d, r -= A d and the next d (into level.z: A d reads
// the old one), each value computed as the serial vector expressions did, so bitwise theirs.
void SmoothedAggregationAmg::smooth(const Level& level, const Vector& b, Vector& x, bool zero_guess,
                                    int degree) const {
  const SparseMatrix& A = op(level);
  const double upper = level.lambda_max, lower = upper / settings_.smoother_range;
  const double theta = 0.5 * (upper + lower), delta = 0.5 * (upper - lower);
  const double sigma = theta / delta;
  double rho = 1.0 / sigma;
  const int n = static_cast<int>(b.size());
  const bool threaded = A.nonZeros() >= parallel_matvec_min_nonzeros;
  const Vector& inverse_diagonal = level.inverse_diagonal;
  Vector &r = level.r, &d = level.d, &next_d = level.z;
  if (zero_guess) {
    x.setZero(n);
    r = b;
    d = inverse_diagonal.cwiseProduct(r) / theta;
  } else {
    r.resize(n);
    d.resize(n);
#pragma omp parallel for schedule(static) if (threaded)
    for (int i = 0; i < n; ++i) {
      r[i] = b[i] + -1.0 * row_times(A, x, i);  // r = b - A x
      d[i] = inverse_diagonal[i] * r[i] / theta;
    }
  }
  for (int k = 0; k < degree; ++k) {
    if (k + 1 == degree) {
      x += d;
      break;
    }
    const double rho_next = 1.0 / (2.0 * sigma - rho);
    const double keep = rho_next * rho, push = 2.0 * rho_next / delta;
    next_d.resize(n);
#pragma omp parallel for schedule(static) if (threaded)
    for (int i = 0; i < n; ++i) {
      x[i] += d[i];
      r[i] += -1.0 * row_times(A, d, i);  // r -= A d
      next_d[i] = keep * d[i] + push * (inverse_diagonal[i] * r[i]);
    }
    d.swap(next_d);
    rho = rho_next;
  }
}

void SmoothedAggregationAmg::cycle(int index, const Vector& b, Vector& x) const {
  const Level& level = levels_[static_cast<std::size_t>(index)];
  if (index + 1 == level_count()) {
    if (dense_coarsest_) {
      x = coarsest_.solve(b);
    } else {
      smooth(level, b, x, true, 4 * settings_.smoother_degree);
    }
    return;
  }
  const Level& next = levels_[static_cast<std::size_t>(index) + 1];
  smooth(level, b, x, true, settings_.smoother_degree);
  level.r = b;
  multiply(op(level), x, level.r, Accumulate::subtract);
  multiply(level.R, level.r, next.b, Accumulate::assign);
  cycle(index + 1, next.b, next.x);
  multiply(level.P, next.x, x, Accumulate::add);
  smooth(level, b, x, false, settings_.smoother_degree);
}

void SmoothedAggregationAmg::apply(const Vector& r, Vector& z) const {
  if (levels_.empty()) throw std::logic_error("SmoothedAggregationAmg::apply before setup");
  cycle(0, r, z);
}

}  // namespace slidewave::solver::linalg
