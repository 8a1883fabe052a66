#include "fea/deformation.hpp"

#include <cholmod.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>

namespace pipegrasp::fea {

namespace {

struct PatternKey {
  std::uint64_t uid;
  int section, n1, n2;
  bool operator==(const PatternKey&) const = default;
};

struct PatternKeyHash {
  std::size_t operator()(const PatternKey& k) const noexcept {
    std::uint64_t h = k.uid * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.section)) + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.n1)) + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.n2)) + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

std::string describe(const BeamModel& m) {
  if (m.model_uid == 0) return "hand-built model";
  return "grasp position (section index " + std::to_string(m.topology_key[0]) + ", " +
         std::to_string(m.topology_key[1]) + "+" + std::to_string(m.topology_key[2]) + " elements)";
}

}  // namespace

// Everything that depends only on a model's topology: the upper-triangle pattern of the
// clamped K, where each element entry lands in it, CHOLMOD's symbolic factor and the dense
// buffers of the three solves.
struct Pattern {
  int n = 0;                                // free DOF
  std::vector<int> dof_of_node;             // first DOF of each node, −1 clamped
  std::vector<int> element_offset;          // into scatter_*: entries of element e
  std::vector<std::uint8_t> scatter_local;  // column-major index into the 12 × 12 element matrix
  std::vector<int> scatter_ax;              // index into A->x
  cholmod_sparse* A = nullptr;
  cholmod_factor* L = nullptr;
  cholmod_dense* B = nullptr;  // n × 3 unit-gravity loads
  cholmod_dense* X = nullptr;
  cholmod_dense* Y = nullptr;
  cholmod_dense* E = nullptr;

  void release(cholmod_common* c) {
    cholmod_free_sparse(&A, c);
    cholmod_free_factor(&L, c);
    cholmod_free_dense(&B, c);
    cholmod_free_dense(&X, c);
    cholmod_free_dense(&Y, c);
    cholmod_free_dense(&E, c);
  }
};

struct DeformationWorkspace::Impl {
  cholmod_common c{};
  BeamModel beam;
  std::unordered_map<PatternKey, std::unique_ptr<Pattern>, PatternKeyHash> cache;
  std::unique_ptr<Pattern> uncached;  // for hand-built models
  // One matrix per run of elements of one group (a section or a part of the split section).
  std::vector<Eigen::Matrix<double, 12, 12>> element_k;
  std::vector<Eigen::Matrix<double, 12, 3>> element_f;  // loads for 1 m/s² along x, y, z
  std::vector<std::size_t> element_matrix;              // per element: index into the above
  UnitGravityResponse response;
  std::uint64_t analyses = 0, factorisations = 0;

  Impl() {
    cholmod_start(&c);
    // Simplicial LDLᵀ: at a few hundred DOF supernodal BLAS calls cost more than they save
    // (measured here: ≈52 µs simplicial vs ≈340 µs supernodal for factor + 3 solves).
    c.supernodal = CHOLMOD_SIMPLICIAL;
    // The fill-reducing order is applied while assembling (see build_pattern).
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NATURAL;
    c.postorder = 0;
    c.print = 0;  // failures reach the caller as FeaError, not as text on stdout
  }
  ~Impl() {
    clear_cache();
    if (uncached) uncached->release(&c);
    cholmod_finish(&c);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void clear_cache() {
    for (auto& [key, p] : cache) p->release(&c);
    cache.clear();
  }

  void build_pattern(const BeamModel& m, Pattern& p);
  Pattern& pattern_for(const BeamModel& m);
  void assemble(const BeamModel& m, Pattern& p);
  void factor(const BeamModel& m, Pattern& p);
  const UnitGravityResponse& solve(const BeamModel& m);
};

void DeformationWorkspace::Impl::build_pattern(const BeamModel& m, Pattern& p) {
  const int nodes = static_cast<int>(m.nodes.size());
  if (m.clamped_node < 0 || m.clamped_node >= nodes) {
    throw std::invalid_argument("fea: clamped node out of range");
  }
  for (const BeamElement& e : m.elements) {
    if (e.node_a < 0 || e.node_a >= nodes || e.node_b < 0 || e.node_b >= nodes ||
        e.node_a == e.node_b) {
      throw std::invalid_argument("fea: element with invalid nodes");
    }
  }
  p.release(&c);

  std::vector<std::vector<int>> adjacent(static_cast<std::size_t>(nodes));
  for (int i = 0; i < nodes; ++i) adjacent[static_cast<std::size_t>(i)].push_back(i);
  for (const BeamElement& e : m.elements) {
    adjacent[static_cast<std::size_t>(e.node_a)].push_back(e.node_b);
    adjacent[static_cast<std::size_t>(e.node_b)].push_back(e.node_a);
  }
  for (auto& adj : adjacent) {
    std::sort(adj.begin(), adj.end());
    adj.erase(std::unique(adj.begin(), adj.end()), adj.end());
  }

  // Fill-reducing order of the free nodes, by AMD on the node graph. K is then assembled
  // already permuted, with each node's 6 DOF kept together, and CHOLMOD factors it in natural
  // order: otherwise every numeric factorisation would first transpose-permute A (measured:
  // a quarter of the time of a warm evaluation).
  std::vector<int> free_index(static_cast<std::size_t>(nodes), -1), free_nodes;
  for (int i = 0; i < nodes; ++i) {
    if (i != m.clamped_node) {
      free_index[static_cast<std::size_t>(i)] = static_cast<int>(free_nodes.size());
      free_nodes.push_back(i);
    }
  }
  const int nf = static_cast<int>(free_nodes.size());
  if (nf == 0) throw std::invalid_argument("fea: model has no free node");
  std::vector<int> order(static_cast<std::size_t>(nf));
  {
    std::size_t nz = 0;
    for (int f : free_nodes) nz += adjacent[static_cast<std::size_t>(f)].size();
    cholmod_sparse* g =
        cholmod_allocate_sparse(static_cast<std::size_t>(nf), static_cast<std::size_t>(nf), nz, 1,
                                1, 1, CHOLMOD_PATTERN, &c);
    if (g == nullptr) throw std::bad_alloc();
    int* gp = static_cast<int*>(g->p);
    int* gi = static_cast<int*>(g->i);
    int k = 0;
    for (int col = 0; col < nf; ++col) {
      gp[col] = k;
      for (int q : adjacent[static_cast<std::size_t>(free_nodes[static_cast<std::size_t>(col)])]) {
        const int fq = free_index[static_cast<std::size_t>(q)];
        if (fq >= 0 && fq <= col) gi[k++] = fq;  // ascending: free_index is monotonic in q
      }
    }
    gp[nf] = k;
    const int ok = cholmod_amd(g, nullptr, 0, order.data(), &c);
    cholmod_free_sparse(&g, &c);
    if (!ok) throw FeaError("fea: AMD ordering failed for " + describe(m));
  }
  p.dof_of_node.assign(static_cast<std::size_t>(nodes), -1);
  std::vector<int> rank(static_cast<std::size_t>(nodes), -1);
  for (int k = 0; k < nf; ++k) {
    const int node = free_nodes[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
    rank[static_cast<std::size_t>(node)] = k;
    p.dof_of_node[static_cast<std::size_t>(node)] = 6 * k;
  }
  p.n = 6 * nf;

  std::vector<int> col_start(static_cast<std::size_t>(p.n) + 1, 0);
  std::vector<int> rows;
  std::vector<int> before;  // neighbours of a node that come before it, by rank
  for (int k = 0; k < nf; ++k) {
    const int node = free_nodes[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
    before.clear();
    for (int q : adjacent[static_cast<std::size_t>(node)]) {
      const int rq = rank[static_cast<std::size_t>(q)];
      if (rq >= 0 && rq < k) before.push_back(rq);
    }
    std::sort(before.begin(), before.end());
    for (int comp = 0; comp < 6; ++comp) {
      col_start[static_cast<std::size_t>(6 * k + comp)] = static_cast<int>(rows.size());
      for (int rq : before) {
        for (int r = 0; r < 6; ++r) rows.push_back(6 * rq + r);
      }
      for (int r = 0; r <= comp; ++r) rows.push_back(6 * k + r);
    }
  }
  col_start[static_cast<std::size_t>(p.n)] = static_cast<int>(rows.size());

  p.A = cholmod_allocate_sparse(static_cast<std::size_t>(p.n), static_cast<std::size_t>(p.n),
                                rows.size(), 1, 1, 1, CHOLMOD_REAL, &c);
  if (p.A == nullptr) throw std::bad_alloc();
  std::memcpy(p.A->p, col_start.data(), col_start.size() * sizeof(int));
  std::memcpy(p.A->i, rows.data(), rows.size() * sizeof(int));
  std::fill_n(static_cast<double*>(p.A->x), rows.size(), 0.0);

  p.element_offset.assign(1, 0);
  p.scatter_local.clear();
  p.scatter_ax.clear();
  for (const BeamElement& e : m.elements) {
    const int node_of[2] = {e.node_a, e.node_b};
    for (int col = 0; col < 12; ++col) {
      const int dc = p.dof_of_node[static_cast<std::size_t>(node_of[col / 6])];
      if (dc < 0) continue;
      const int gc = dc + col % 6;
      for (int row = 0; row < 12; ++row) {
        const int dr = p.dof_of_node[static_cast<std::size_t>(node_of[row / 6])];
        if (dr < 0) continue;
        const int gr = dr + row % 6;
        if (gr > gc) continue;
        const int* first = rows.data() + col_start[static_cast<std::size_t>(gc)];
        const int* last = rows.data() + col_start[static_cast<std::size_t>(gc) + 1];
        const int* hit = std::lower_bound(first, last, gr);
        p.scatter_local.push_back(static_cast<std::uint8_t>(col * 12 + row));
        p.scatter_ax.push_back(static_cast<int>(hit - rows.data()));
      }
    }
    p.element_offset.push_back(static_cast<int>(p.scatter_ax.size()));
  }

  p.L = cholmod_analyze(p.A, &c);
  if (p.L != nullptr && p.L->ordering != CHOLMOD_NATURAL) cholmod_free_factor(&p.L, &c);
  if (p.L == nullptr) throw FeaError("fea: CHOLMOD symbolic analysis failed for " + describe(m));
  ++analyses;
  p.B = cholmod_zeros(static_cast<std::size_t>(p.n), 3, CHOLMOD_REAL, &c);
  if (p.B == nullptr) throw std::bad_alloc();
}

Pattern& DeformationWorkspace::Impl::pattern_for(const BeamModel& m) {
  if (m.model_uid == 0) {
    if (!uncached) uncached = std::make_unique<Pattern>();
    build_pattern(m, *uncached);
    return *uncached;
  }
  const PatternKey key{m.model_uid, m.topology_key[0], m.topology_key[1], m.topology_key[2]};
  if (auto it = cache.find(key); it != cache.end()) return *it->second;
  if (cache.size() >= DeformationWorkspace::kMaxPatterns) clear_cache();
  auto p = std::make_unique<Pattern>();
  try {
    build_pattern(m, *p);
  } catch (...) {
    p->release(&c);
    throw;
  }
  return *cache.emplace(key, std::move(p)).first->second;
}

void DeformationWorkspace::Impl::assemble(const BeamModel& m, Pattern& p) {
  const std::size_t ne = m.elements.size();
  if (element_k.size() < ne) {
    element_k.resize(ne);
    element_f.resize(ne);
  }
  element_matrix.resize(ne);  // no allocation once grown
  std::size_t distinct = 0;
  for (std::size_t e = 0; e < ne; ++e) {
    const BeamElement& el = m.elements[e];
    if (e > 0 && el.group == m.elements[e - 1].group) {
      element_matrix[e] = element_matrix[e - 1];
      continue;
    }
    const Eigen::Vector3d& a = m.nodes[static_cast<std::size_t>(el.node_a)];
    const Eigen::Vector3d& b = m.nodes[static_cast<std::size_t>(el.node_b)];
    element_k[distinct] = element_stiffness(a, b, el.props);
    for (int k = 0; k < 3; ++k) {
      element_f[distinct].col(k) = element_gravity_load(a, b, el.props, Eigen::Vector3d::Unit(k));
    }
    element_matrix[e] = distinct++;
  }

  double* ax = static_cast<double*>(p.A->x);
  std::fill_n(ax, p.A->nzmax, 0.0);
  double* bx = static_cast<double*>(p.B->x);
  const std::size_t n = static_cast<std::size_t>(p.n);
  std::fill_n(bx, 3 * n, 0.0);
  for (std::size_t e = 0; e < ne; ++e) {
    const std::size_t mi = element_matrix[e];
    const double* kv = element_k[mi].data();
    const int end = p.element_offset[e + 1];
    for (int s = p.element_offset[e]; s < end; ++s) {
      ax[p.scatter_ax[static_cast<std::size_t>(s)]] +=
          kv[p.scatter_local[static_cast<std::size_t>(s)]];
    }
    const BeamElement& el = m.elements[e];
    const int node_of[2] = {el.node_a, el.node_b};
    for (int end_i = 0; end_i < 2; ++end_i) {
      const int d = p.dof_of_node[static_cast<std::size_t>(node_of[end_i])];
      if (d < 0) continue;  // the clamp takes this load as reaction
      for (int k = 0; k < 3; ++k) {
        for (int r = 0; r < 6; ++r) {
          bx[static_cast<std::size_t>(k) * n + static_cast<std::size_t>(d + r)] +=
              element_f[mi](6 * end_i + r, k);
        }
      }
    }
  }
}

void DeformationWorkspace::Impl::factor(const BeamModel& m, Pattern& p) {
  c.status = CHOLMOD_OK;
  const int ok = cholmod_factorize(p.A, p.L, &c);
  ++factorisations;
  bool posdef = ok != 0 && c.status == CHOLMOD_OK && p.L->minor >= p.L->n;
  if (posdef && !p.L->is_ll) {
    // CHOLMOD's LDLᵀ only stops at a zero pivot; a negative one would silently give an
    // indefinite "solution", so D is checked here.
    const int* lp = static_cast<const int*>(p.L->p);
    const double* lx = static_cast<const double*>(p.L->x);
    for (std::size_t j = 0; j < p.L->n; ++j) {
      const double d = lx[lp[j]];
      if (!(d > 0) || !std::isfinite(d)) {
        posdef = false;
        break;
      }
    }
  }
  if (!posdef) {
    throw FeaError("fea: stiffness matrix is not positive definite for " + describe(m) +
                   " (a part of the pipe is not held by the clamp, or a section constant is "
                   "not positive)");
  }
}

const UnitGravityResponse& DeformationWorkspace::Impl::solve(const BeamModel& m) {
  Pattern& p = pattern_for(m);
  assemble(m, p);
  try {
    factor(m, p);
  } catch (...) {
    // The factor now holds a partial numeric factorisation; start afresh next time.
    if (m.model_uid != 0) {
      const PatternKey key{m.model_uid, m.topology_key[0], m.topology_key[1], m.topology_key[2]};
      if (auto it = cache.find(key); it != cache.end()) {
        it->second->release(&c);
        cache.erase(it);
      }
    }
    throw;
  }
  // cholmod_solve2 (CHOLMOD 3) allocates its workspace Y as 4 × n and leaves it reshaped to
  // 3 × n, which would make the next call free and reallocate it. Restoring the allocated
  // shape (within nzmax, so always safe) keeps warm evaluations free of allocation; should a
  // CHOLMOD version want another shape, it simply reallocates as before.
  const std::size_t n = static_cast<std::size_t>(p.n);
  if (p.Y != nullptr && p.Y->ncol == n && p.Y->nzmax >= 4 * n) {
    p.Y->nrow = 4;
    p.Y->d = 4;
  }
  if (!cholmod_solve2(CHOLMOD_A, p.L, p.B, nullptr, &p.X, nullptr, &p.Y, &p.E, &c)) {
    throw FeaError("fea: CHOLMOD solve failed for " + describe(m));
  }
  const double* x = static_cast<const double*>(p.X->x);
  for (std::size_t i = 0; i < 3 * n; ++i) {
    if (!std::isfinite(x[i])) throw FeaError("fea: non-finite displacement for " + describe(m));
  }
  response.model_ = &m;
  response.dof_of_node_ = p.dof_of_node.data();
  response.x_ = x;
  response.n_ = p.n;
  return response;
}

DeformationWorkspace::DeformationWorkspace() : impl_(std::make_unique<Impl>()) {}
DeformationWorkspace::~DeformationWorkspace() = default;
DeformationWorkspace::DeformationWorkspace(DeformationWorkspace&&) noexcept = default;
DeformationWorkspace& DeformationWorkspace::operator=(DeformationWorkspace&&) noexcept = default;

const UnitGravityResponse& DeformationWorkspace::solve(const FeaModel& model, int section,
                                                       double len_m) {
  build_beam_model(model, section, len_m, impl_->beam);
  return impl_->solve(impl_->beam);
}

const UnitGravityResponse& DeformationWorkspace::solve(const BeamModel& model) {
  if (&model != &impl_->beam) impl_->beam = model;
  return impl_->solve(impl_->beam);
}

Eigen::VectorXd DeformationWorkspace::solve_direct(const FeaModel& model, int section, double len_m,
                                                   const Eigen::Vector3d& g_pipe) {
  const UnitGravityResponse& r = solve(model, section, len_m);  // factors K (and fills B)
  const BeamModel& m = impl_->beam;
  const PatternKey key{m.model_uid, m.topology_key[0], m.topology_key[1], m.topology_key[2]};
  Pattern& p = *impl_->cache.at(key);
  // The load of g itself, assembled element by element (not as a combination of B's columns).
  cholmod_dense* b = cholmod_zeros(static_cast<std::size_t>(p.n), 1, CHOLMOD_REAL, &impl_->c);
  double* bx = static_cast<double*>(b->x);
  for (const BeamElement& el : m.elements) {
    const auto f =
        element_gravity_load(m.nodes[static_cast<std::size_t>(el.node_a)],
                             m.nodes[static_cast<std::size_t>(el.node_b)], el.props, g_pipe);
    const int node_of[2] = {el.node_a, el.node_b};
    for (int end_i = 0; end_i < 2; ++end_i) {
      const int d = p.dof_of_node[static_cast<std::size_t>(node_of[end_i])];
      if (d < 0) continue;
      for (int i = 0; i < 6; ++i) bx[d + i] += f(6 * end_i + i);
    }
  }
  cholmod_dense* x = cholmod_solve(CHOLMOD_A, p.L, b, &impl_->c);
  cholmod_free_dense(&b, &impl_->c);
  if (x == nullptr) throw FeaError("fea: CHOLMOD solve failed for " + describe(m));
  Eigen::VectorXd u = Eigen::VectorXd::Zero(6 * static_cast<Eigen::Index>(m.nodes.size()));
  const double* xx = static_cast<const double*>(x->x);
  for (int node = 0; node < r.node_count(); ++node) {
    const int d = p.dof_of_node[static_cast<std::size_t>(node)];
    if (d >= 0) {
      for (int i = 0; i < 6; ++i) u(6 * node + i) = xx[d + i];
    }
  }
  cholmod_free_dense(&x, &impl_->c);
  return u;
}

std::uint64_t DeformationWorkspace::symbolic_analyses() const noexcept { return impl_->analyses; }
std::uint64_t DeformationWorkspace::numeric_factorisations() const noexcept {
  return impl_->factorisations;
}

Eigen::Matrix<double, 6, 1> UnitGravityResponse::displacement(int node,
                                                              const Eigen::Vector3d& g) const {
  return unit_displacements(node) * g;
}

Eigen::Matrix<double, 6, 3> UnitGravityResponse::unit_displacements(int node) const {
  Eigen::Matrix<double, 6, 3> u = Eigen::Matrix<double, 6, 3>::Zero();
  if (node < 0 || node >= node_count()) throw std::out_of_range("fea: node index out of range");
  const int d = dof_of_node_[node];
  if (d < 0) return u;
  const std::size_t n = static_cast<std::size_t>(n_);
  for (std::size_t k = 0; k < 3; ++k) {
    for (int i = 0; i < 6; ++i)
      u(i, static_cast<Eigen::Index>(k)) = x_[k * n + static_cast<std::size_t>(d + i)];
  }
  return u;
}

Eigen::Matrix<double, 6, Eigen::Dynamic> UnitGravityResponse::displacements(
    const Eigen::Vector3d& g) const {
  Eigen::Matrix<double, 6, Eigen::Dynamic> u(6, node_count());
  for (int m = 0; m < node_count(); ++m) u.col(m) = displacement(m, g);
  return u;
}

double UnitGravityResponse::max_translation_m(const Eigen::Vector3d& g) const {
  const std::size_t n = static_cast<std::size_t>(n_);
  const double* x0 = x_;
  const double* x1 = x_ + n;
  const double* x2 = x_ + 2 * n;
  double best = 0;
  // Rotational DOF are skipped: the node blocks are [u, θ] and only u is a displacement.
  for (std::size_t d = 0; d < n; d += 6) {
    double sq = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      const double v = g.x() * x0[d + i] + g.y() * x1[d + i] + g.z() * x2[d + i];
      sq += v * v;
    }
    best = std::max(best, sq);
  }
  return std::sqrt(best);
}

double max_deformations_mm(const UnitGravityResponse& response,
                           std::span<const Eigen::Matrix3d> pipe_orientations,
                           const Eigen::Vector3d& gravity_world, std::span<double> out_mm) {
  if (out_mm.size() != pipe_orientations.size()) {
    throw std::invalid_argument("fea: max_deformations_mm: output size differs from waypoints");
  }
  double o2 = 0;
  for (std::size_t i = 0; i < pipe_orientations.size(); ++i) {
    const Eigen::Vector3d g_pipe = pipe_orientations[i].transpose() * gravity_world;
    out_mm[i] = 1000.0 * response.max_translation_m(g_pipe);
    if (i > 0) o2 += out_mm[i];
  }
  return o2;
}

PositionDeformation deformation(const FeaModel& model, int section, double len_m,
                                std::span<const Eigen::Matrix3d> pipe_orientations,
                                DeformationWorkspace& workspace) {
  const UnitGravityResponse& r = workspace.solve(model, section, len_m);
  PositionDeformation out;
  out.max_deform_mm.resize(pipe_orientations.size());
  out.o2_mm =
      max_deformations_mm(r, pipe_orientations, model.settings().gravity_world, out.max_deform_mm);
  return out;
}

DisplacedShape displaced_shape(const FeaModel& model, int section, double len_m,
                               const Eigen::Vector3d& g_pipe, DeformationWorkspace& workspace,
                               double scale) {
  const UnitGravityResponse& r = workspace.solve(model, section, len_m);
  const BeamModel& m = r.model();
  DisplacedShape s;
  s.rest_m = m.nodes;
  s.displaced_m.resize(m.nodes.size());
  for (int i = 0; i < r.node_count(); ++i) {
    s.displaced_m[static_cast<std::size_t>(i)] =
        m.nodes[static_cast<std::size_t>(i)] + scale * r.displacement(i, g_pipe).head<3>();
  }
  s.elements.reserve(m.elements.size());
  for (const BeamElement& e : m.elements) s.elements.push_back({e.node_a, e.node_b});
  s.clamped_node = m.clamped_node;
  s.max_translation_m = r.max_translation_m(g_pipe);
  return s;
}

DeformationMemo::DeformationMemo(const FeaModel& model,
                                 std::vector<Eigen::Matrix3d> pipe_orientations)
    : model_(&model), orientations_(std::move(pipe_orientations)) {}

std::size_t DeformationMemo::KeyHash::operator()(const Key& k) const noexcept {
  return static_cast<std::size_t>(
      k.len_bits * 0x9E3779B97F4A7C15ull ^
      static_cast<std::uint64_t>(static_cast<std::uint32_t>(k.section)));
}

DeformationMemo::Key DeformationMemo::key_of(int section, double len_m) noexcept {
  const double len = len_m == 0 ? 0.0 : len_m;  // −0 and +0 are one position
  return Key{section, std::bit_cast<std::uint64_t>(len)};
}

const PositionDeformation& DeformationMemo::get(int section, double len_m,
                                                DeformationWorkspace& workspace) {
  const Key key = key_of(section, len_m);
  {
    std::shared_lock lock(mutex_);
    if (auto it = entries_.find(key); it != entries_.end()) {
      hits_.fetch_add(1, std::memory_order_relaxed);
      return it->second.value;
    }
  }
  // Computed outside the lock so that threads solving different positions do not serialise.
  PositionDeformation value = deformation(*model_, section, len_m, orientations_, workspace);
  misses_.fetch_add(1, std::memory_order_relaxed);
  std::unique_lock lock(mutex_);
  return entries_.try_emplace(key, Entry{std::move(value), true}).first->second.value;
}

bool DeformationMemo::insert(int section, double len_m, PositionDeformation value) {
  if (value.max_deform_mm.size() != orientations_.size()) {
    throw std::invalid_argument("DeformationMemo::insert: " +
                                std::to_string(value.max_deform_mm.size()) +
                                " waypoint deformations for a trajectory of " +
                                std::to_string(orientations_.size()));
  }
  if (section < 0 || section >= model_->section_count()) {
    throw std::out_of_range("DeformationMemo::insert: no section " + std::to_string(section));
  }
  const Key key = key_of(section, len_m);
  std::unique_lock lock(mutex_);
  return entries_.try_emplace(key, Entry{std::move(value), false}).second;
}

std::vector<MemoEntry> DeformationMemo::snapshot() const {
  std::vector<MemoEntry> out;
  {
    std::shared_lock lock(mutex_);
    out.reserve(entries_.size());
    for (const auto& [key, entry] : entries_) {
      out.push_back({key.section, std::bit_cast<double>(key.len_bits), entry.value, entry.computed});
    }
  }
  // Sorted outside the lock; the map's order is unspecified, a caller's output should not be.
  std::sort(out.begin(), out.end(), [](const MemoEntry& a, const MemoEntry& b) {
    return a.section != b.section ? a.section < b.section : a.len_m < b.len_m;
  });
  return out;
}

std::size_t DeformationMemo::size() const {
  std::shared_lock lock(mutex_);
  return entries_.size();
}
std::uint64_t DeformationMemo::hits() const { return hits_.load(std::memory_order_relaxed); }
std::uint64_t DeformationMemo::misses() const { return misses_.load(std::memory_order_relaxed); }

Eigen::Vector3d DeformationMemo::gravity_in_pipe(std::size_t waypoint) const {
  return orientations_.at(waypoint).transpose() * model_->settings().gravity_world;
}

DisplacedShape DeformationMemo::displaced_shape_at(int section, double len_m, std::size_t waypoint,
                                                   DeformationWorkspace& workspace, double scale) const {
  return displaced_shape(*model_, section, len_m, gravity_in_pipe(waypoint), workspace, scale);
}

}  // namespace pipegrasp::fea
