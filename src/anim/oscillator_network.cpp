#include "anim/oscillator_network.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace crowdsynth {
namespace {

// RK4's stability interval on the negative real axis is (-2.785, 0].
constexpr double kRk4RealStability = 2.78;
// A frame remainder this close (in substeps) to a whole substep counts as whole, so that frame
// times such as 1/60 s, which are not exact in binary, still cover 2 substeps of 1/120 s.
constexpr double kSubstepSlack = 1e-6;

// `what` is a literal: the message is built only on failure, so that a check that passes (every
// step of a coupling ramp validates the graph) allocates nothing.
void require(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("oscillator network: ") + what);
}

// dv = v' at (y, v) for every oscillator; reads only y, v (the previous stage), writes only dv.
template <typename T>
void velocity_slope(const OscillatorState<T>& s, const OscillatorParams& p,
                    const CouplingGraph* graph, const T* y, const T* v, T* dv) {
  const int S = s.sources;
  const T lambda = static_cast<T>(p.lambda);
  const T k = static_cast<T>(p.k);
  const T alpha = static_cast<T>(p.alpha);
  const T beta = static_cast<T>(p.beta);
  const T sources = static_cast<T>(S);
  const bool between = graph != nullptr && p.beta != 0.0;
  const bool weighted = between && !graph->weights.empty();
  for (int c = 0; c < s.characters; ++c) {
    const int base = c * S;
    const T w2 = s.w0[c] * s.w0[c];
    T sum_v = T(0);
    for (int j = 0; j < S; ++j) sum_v += v[base + j];
    for (int j = 0; j < S; ++j) {
      const T yj = y[base + j];
      const T vj = v[base + j];
      // alpha sum_{l != j} (v_l - v_j) = alpha (sum_l v_l - S v_j)
      dv[base + j] = -lambda * (yj * yj - k) * vj - w2 * yj + alpha * (sum_v - sources * vj);
    }
    if (!between) continue;
    for (int32_t e = graph->offsets[c]; e < graph->offsets[c + 1]; ++e) {
      const int nb = graph->neighbours[e] * S;
      const T gain = weighted ? beta * static_cast<T>(graph->weights[e]) : beta;
      for (int j = 0; j < S; ++j) dv[base + j] += gain * (v[nb + j] - v[base + j]);
    }
  }
}

// y = L_sym x for the Laplacian of the symmetric part (W + W^T) / 2 of the graph.
void laplacian_apply(const CouplingGraph& g, const std::vector<double>& x, std::vector<double>& y) {
  std::fill(y.begin(), y.end(), 0.0);
  for (int i = 0; i < g.nodes(); ++i) {
    for (int32_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
      const int n = g.neighbours[e];
      const double h = 0.5 * (g.weights.empty() ? 1.0 : g.weights[e]);
      const double d = h * (x[i] - x[n]);
      y[i] += d;
      y[n] -= d;
    }
  }
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

void remove_mean(std::vector<double>& x) {
  double m = 0.0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  for (double& v : x) v -= m;
}

// Number of eigenvalues of the symmetric tridiagonal (a, b) below x (Sturm count by the LDL^T
// pivots).
int eigenvalues_below(const std::vector<double>& a, const std::vector<double>& b, double x) {
  int count = 0;
  double d = 1.0;
  for (size_t i = 0; i < a.size(); ++i) {
    const double off = i == 0 ? 0.0 : b[i - 1] * b[i - 1];
    d = a[i] - x - (i == 0 ? 0.0 : off / d);
    if (d == 0.0) d = -std::numeric_limits<double>::min();
    if (d < 0.0) ++count;
  }
  return count;
}

// Solves (T - sigma I) x = r by the Thomas algorithm (T - sigma I positive definite here).
void tridiagonal_solve(const std::vector<double>& a, const std::vector<double>& b, double sigma,
                       std::vector<double>& x) {
  const size_t m = a.size();
  std::vector<double> c(m, 0.0);
  double d = a[0] - sigma;
  c[0] = m > 1 ? b[0] / d : 0.0;
  x[0] /= d;
  for (size_t i = 1; i < m; ++i) {
    d = (a[i] - sigma) - b[i - 1] * c[i - 1];
    if (i + 1 < m) c[i] = b[i] / d;
    x[i] = (x[i] - b[i - 1] * x[i - 1]) / d;
  }
  for (size_t i = m - 1; i-- > 0;) x[i] -= c[i] * x[i + 1];
}

uint64_t splitmix64(uint64_t& s) {
  uint64_t z = (s += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace

CouplingGraph coupling_graph_from_edges(int nodes, std::span<const std::pair<int, int>> edges,
                                        std::span<const float> weights) {
  require(nodes >= 0, "graph needs nodes >= 0");
  require(weights.empty() || weights.size() == edges.size(),
          "edge weights must be empty or one per edge");
  std::vector<int32_t> degree(static_cast<size_t>(nodes), 0);
  for (const auto& [a, b] : edges) {
    require(a >= 0 && a < nodes && b >= 0 && b < nodes, "edge node out of range");
    require(a != b, "self loop in edge list");
    ++degree[a];
    ++degree[b];
  }
  CouplingGraph g;
  g.offsets.assign(static_cast<size_t>(nodes) + 1, 0);
  for (int i = 0; i < nodes; ++i) g.offsets[i + 1] = g.offsets[i] + degree[i];
  g.neighbours.resize(static_cast<size_t>(g.offsets.back()));
  if (!weights.empty()) g.weights.resize(g.neighbours.size());
  std::vector<int32_t> fill(g.offsets.begin(), g.offsets.end() - 1);
  for (size_t e = 0; e < edges.size(); ++e) {
    const auto [a, b] = edges[e];
    const int32_t ea = fill[a]++, eb = fill[b]++;
    g.neighbours[ea] = b;
    g.neighbours[eb] = a;
    if (!weights.empty()) g.weights[ea] = g.weights[eb] = weights[e];
  }
  return g;
}

template <typename T>
OscillatorState<T>::OscillatorState(int characters_in, int sources_in, double w0_in)
    : characters(characters_in), sources(sources_in) {
  require(characters_in >= 0, "characters must be >= 0");
  require(sources_in >= 1, "sources must be >= 1");
  require(w0_in > 0.0, "w0 must be > 0");
  y.assign(static_cast<size_t>(size()), T(0));
  ydot.assign(static_cast<size_t>(size()), T(0));
  w0.assign(static_cast<size_t>(characters), static_cast<T>(w0_in));
}

template <typename T>
OscillatorWorkspace<T>::OscillatorWorkspace(int characters_in, int sources_in)
    : characters(characters_in), sources(sources_in) {
  require(characters_in >= 0, "workspace characters must be >= 0");
  require(sources_in >= 1, "workspace sources must be >= 1");
  const size_t n = static_cast<size_t>(characters_in) * static_cast<size_t>(sources_in);
  stage_y.assign(n, T(0));
  stage_v.assign(n, T(0));
  slope_v.assign(n, T(0));
  sum_y.assign(n, T(0));
  sum_v.assign(n, T(0));
}

void validate_coupling_graph(const CouplingGraph& graph) {
  require(!graph.offsets.empty() && graph.offsets.front() == 0, "graph offsets must start at 0");
  for (size_t i = 1; i < graph.offsets.size(); ++i)
    require(graph.offsets[i] >= graph.offsets[i - 1], "graph offsets must be non-decreasing");
  require(static_cast<size_t>(graph.offsets.back()) == graph.neighbours.size(),
          "graph offsets.back() must equal neighbours.size()");
  for (int32_t n : graph.neighbours)
    require(n >= 0 && n < graph.nodes(), "graph neighbour index out of range");
  require(graph.weights.empty() || graph.weights.size() == graph.neighbours.size(),
          "graph weights must be empty or one per neighbour");
}

template <typename T>
void validate_oscillator_network(const OscillatorState<T>& state, const OscillatorParams& p,
                                 const CouplingGraph* graph,
                                 const OscillatorWorkspace<T>& workspace) {
  require(std::isfinite(p.lambda) && p.lambda >= 0.0, "params.lambda must be >= 0");
  require(std::isfinite(p.k) && p.k > 0.0, "params.k must be > 0");
  require(std::isfinite(p.alpha) && p.alpha >= 0.0, "params.alpha must be >= 0");
  require(std::isfinite(p.beta) && p.beta >= 0.0, "params.beta must be >= 0");
  require(std::isfinite(p.dt) && p.dt > 0.0, "params.dt must be > 0");
  const size_t n = static_cast<size_t>(state.size());
  require(state.y.size() == n && state.ydot.size() == n,
          "state.y/ydot must be characters x sources");
  require(state.w0.size() == static_cast<size_t>(state.characters),
          "state.w0 must be per character");
  for (T w : state.w0)
    require(std::isfinite(static_cast<double>(w)) && w > T(0), "state.w0 must be > 0");
  require(workspace.characters == state.characters && workspace.sources == state.sources,
          "workspace sizes differ from the state's");
  if (graph != nullptr) {
    validate_coupling_graph(*graph);
    require(graph->nodes() == state.characters, "graph nodes must equal characters");
  }
}

template <typename T>
void oscillator_step(OscillatorState<T>& s, const OscillatorParams& p, const CouplingGraph* graph,
                     OscillatorWorkspace<T>& ws) {
  assert(ws.characters == s.characters && ws.sources == s.sources);
  assert(s.y.size() == static_cast<size_t>(s.size()) &&
         s.w0.size() == static_cast<size_t>(s.characters));
  assert(graph == nullptr || graph->nodes() == s.characters);
  const size_t n = static_cast<size_t>(s.size());
  const T h = static_cast<T>(p.dt);
  const T half = h / T(2);
  T* y = s.y.data();
  T* v = s.ydot.data();
  T* sy = ws.stage_y.data();
  T* sv = ws.stage_v.data();
  T* dv = ws.slope_v.data();
  T* ay = ws.sum_y.data();
  T* av = ws.sum_v.data();
  // k1 at the old state.
  velocity_slope(s, p, graph, y, v, dv);
  for (size_t i = 0; i < n; ++i) {
    ay[i] = v[i];
    av[i] = dv[i];
    sy[i] = y[i] + half * v[i];
    sv[i] = v[i] + half * dv[i];
  }
  // k2 and k3 at the midpoints, k4 at the end; each stage reads only the previous one.
  velocity_slope(s, p, graph, sy, sv, dv);
  for (size_t i = 0; i < n; ++i) {
    ay[i] += T(2) * sv[i];
    av[i] += T(2) * dv[i];
    sy[i] = y[i] + half * sv[i];
    sv[i] = v[i] + half * dv[i];
  }
  velocity_slope(s, p, graph, sy, sv, dv);
  for (size_t i = 0; i < n; ++i) {
    ay[i] += T(2) * sv[i];
    av[i] += T(2) * dv[i];
    sy[i] = y[i] + h * sv[i];
    sv[i] = v[i] + h * dv[i];
  }
  velocity_slope(s, p, graph, sy, sv, dv);
  const T sixth = h / T(6);
  for (size_t i = 0; i < n; ++i) {
    y[i] += sixth * (ay[i] + sv[i]);
    v[i] += sixth * (av[i] + dv[i]);
  }
  ++s.substeps;
}

int take_substeps(double& pending_s, double dt, double frame_s) {
  if (frame_s > 0.0) pending_s += frame_s;
  const double whole = std::floor(pending_s / dt + kSubstepSlack);
  if (!(whole < double(kMaxSubstepsPerAdvance))) {  // also NaN or infinite time
    pending_s = 0.0;
    return std::isfinite(whole) ? kMaxSubstepsPerAdvance : 0;
  }
  const int count = whole > 0.0 ? static_cast<int>(whole) : 0;
  pending_s = std::max(0.0, pending_s - count * dt);
  return count;
}

template <typename T>
int oscillator_advance(OscillatorState<T>& s, const OscillatorParams& p, const CouplingGraph* graph,
                       OscillatorWorkspace<T>& ws, double frame_s) {
  assert(p.dt > 0.0);
  const int count = take_substeps(s.pending_s, p.dt, frame_s);
  for (int i = 0; i < count; ++i) oscillator_step(s, p, graph, ws);
  return count;
}

double oscillator_phase(double y, double ydot, double w0) {
  return std::atan2(-ydot / w0, y);
}

double oscillator_amplitude(double y, double ydot, double w0) {
  return std::hypot(y, ydot / w0);
}

template <typename T>
double order_parameter(const OscillatorState<T>& s, int source) {
  assert(source >= 0 && source < s.sources);
  if (s.characters == 0) return 0.0;
  double re = 0.0, im = 0.0;
  for (int c = 0; c < s.characters; ++c) {
    const double y = s.y[c * s.sources + source];
    const double q = -static_cast<double>(s.ydot[c * s.sources + source]) / s.w0[c];
    const double a = std::hypot(y, q);
    if (a == 0.0) continue;  // phase undefined at the equilibrium: contributes nothing
    re += y / a;
    im += q / a;
  }
  return std::hypot(re, im) / s.characters;
}

AlgebraicConnectivity algebraic_connectivity(const CouplingGraph& g, int max_iterations) {
  validate_coupling_graph(g);
  require(max_iterations >= 1, "algebraic_connectivity needs max_iterations >= 1");
  AlgebraicConnectivity out;
  const int n = g.nodes();
  if (n < 2) return out;
  const double scale = std::max(laplacian_max_eigenvalue_bound(g), 1e-300);
  const int m_max = std::min(max_iterations, n - 1);  // the complement of 1 has n - 1 dimensions
  std::vector<std::vector<double>> q;
  q.reserve(static_cast<size_t>(m_max));
  std::vector<double> a, b;  // tridiagonal: diagonal a, off-diagonal b
  std::vector<double> x(static_cast<size_t>(n)), w(static_cast<size_t>(n));
  uint64_t seed = 0x5eed0a11ull;
  for (double& xi : x) xi = static_cast<double>(splitmix64(seed) >> 11) * 0x1.0p-53 - 0.5;
  remove_mean(x);
  double norm = std::sqrt(dot(x, x));
  for (double& xi : x) xi /= norm;
  q.push_back(x);
  for (int j = 0; j < m_max; ++j) {
    laplacian_apply(g, q[j], w);
    a.push_back(dot(q[j], w));
    // Full reorthogonalization (twice is enough, Parlett), also against the constant vector.
    for (int pass = 0; pass < 2; ++pass) {
      remove_mean(w);
      for (const auto& qi : q) {
        const double c = dot(qi, w);
        for (int i = 0; i < n; ++i) w[i] -= c * qi[i];
      }
    }
    norm = std::sqrt(dot(w, w));
    out.iterations = j + 1;
    if (norm <= 1e-10 * scale || j + 1 == m_max) {
      out.exact = norm <= 1e-10 * scale || j + 1 == n - 1;
      break;
    }
    b.push_back(norm);
    for (double& wi : w) wi /= norm;
    q.push_back(w);
  }
  b.resize(a.size() > 0 ? a.size() - 1 : 0);
  // Smallest eigenvalue of the tridiagonal matrix by bisection on the Sturm count.
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (size_t i = 0; i < a.size(); ++i) {
    const double r = (i > 0 ? b[i - 1] : 0.0) + (i < b.size() ? b[i] : 0.0);
    lo = std::min(lo, a[i] - r);
    hi = std::max(hi, a[i] + r);
  }
  const double gersh_lo = lo, gersh_hi = hi;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * scale; ++it) {
    const double mid = 0.5 * (lo + hi);
    (eigenvalues_below(a, b, mid) >= 1 ? hi : lo) = mid;
  }
  const double theta = 0.5 * (lo + hi);
  // Largest eigenvalue of the tridiagonal matrix, the same way.
  lo = gersh_lo;
  hi = gersh_hi;
  const int m = static_cast<int>(a.size());
  for (int it = 0; it < 200 && hi - lo > 1e-15 * scale; ++it) {
    const double mid = 0.5 * (lo + hi);
    (eigenvalues_below(a, b, mid) >= m ? hi : lo) = mid;
  }
  out.lambda_max = 0.5 * (lo + hi);
  // Ritz vector by inverse iteration (T - sigma I is positive definite for sigma < theta).
  std::vector<double> s(a.size(), 1.0);
  const double sigma = theta - 1e-9 * scale;
  for (int it = 0; it < 4; ++it) {
    tridiagonal_solve(a, b, sigma, s);
    const double sn = std::sqrt(dot(s, s));
    for (double& si : s) si /= sn;
  }
  std::fill(x.begin(), x.end(), 0.0);
  for (size_t j = 0; j < s.size(); ++j)
    for (int i = 0; i < n; ++i) x[i] += s[j] * q[j][i];
  laplacian_apply(g, x, w);
  double r2 = 0.0;
  for (int i = 0; i < n; ++i) r2 += (w[i] - theta * x[i]) * (w[i] - theta * x[i]);
  out.lambda2 = std::max(0.0, theta);
  out.residual = std::sqrt(r2 / std::max(dot(x, x), 1e-300));
  return out;
}

double laplacian_max_eigenvalue_bound(const CouplingGraph& g) {
  std::vector<double> degree(static_cast<size_t>(std::max(g.nodes(), 0)), 0.0);
  for (int i = 0; i < g.nodes(); ++i) {
    for (int32_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
      const double h = 0.5 * std::abs(g.weights.empty() ? 1.0 : g.weights[e]);
      degree[i] += h;
      degree[g.neighbours[e]] += h;
    }
  }
  double d = 0.0;
  for (double v : degree) d = std::max(d, v);
  return 2.0 * d;
}

double contraction_margin(double gain, double lambda2, const OscillatorParams& p) {
  return gain * lambda2 - p.lambda * p.k;
}

double within_character_margin(const OscillatorParams& p, int sources) {
  // A single source has nothing to lock to: the margin is that of an empty coupling.
  return contraction_margin(p.alpha, sources > 1 ? sources : 0, p);
}

double between_character_margin(const OscillatorParams& p, double lambda2) {
  return contraction_margin(p.beta, lambda2, p);
}

double stable_substep_bound(const OscillatorParams& p, int sources, const CouplingGraph* graph) {
  const double y_max2 = 2.2 * 2.2 * p.k;
  const double rate = p.alpha * (sources > 1 ? sources : 0) +
                      (graph ? p.beta * laplacian_max_eigenvalue_bound(*graph) : 0.0) +
                      p.lambda * (y_max2 - p.k);
  return rate > 0.0 ? kRk4RealStability / rate : std::numeric_limits<double>::infinity();
}

#define CROWDSYNTH_OSCILLATOR_INSTANTIATE(T)                                                      \
  template struct OscillatorState<T>;                                                             \
  template struct OscillatorWorkspace<T>;                                                         \
  template void validate_oscillator_network(const OscillatorState<T>&, const OscillatorParams&,   \
                                            const CouplingGraph*, const OscillatorWorkspace<T>&); \
  template void oscillator_step(OscillatorState<T>&, const OscillatorParams&,                     \
                                const CouplingGraph*, OscillatorWorkspace<T>&);                   \
  template int oscillator_advance(OscillatorState<T>&, const OscillatorParams&,                   \
                                  const CouplingGraph*, OscillatorWorkspace<T>&, double);         \
  template double order_parameter(const OscillatorState<T>&, int);
CROWDSYNTH_OSCILLATOR_INSTANTIATE(float)
CROWDSYNTH_OSCILLATOR_INSTANTIATE(double)
#undef CROWDSYNTH_OSCILLATOR_INSTANTIATE

}  // namespace crowdsynth
