#include "crowd/crowd_coupling.h"

#include <algorithm>
#include <random>
#include <stdexcept>

namespace crowdsynth {

CrowdCoupling::CrowdCoupling(const Scene& scene, std::span<const int> group_of, const OscillatorParams& oscillator,
                             int sources)
    : osc_(oscillator), sources_(sources), grid_(std::max(0.5f, scene.coupling.radius)) {
  const int n = int(group_of.size());
  if (n != scene.count()) throw std::invalid_argument("coupling: group_of has the wrong size");
  const float inv_beta = osc_.beta > 0.0 ? float(1.0 / osc_.beta) : 1.0f;
  // Group edges.
  int first = 0;
  for (size_t g = 0; g < scene.groups.size(); ++g) {
    const SceneGroup& group = scene.groups[g];
    const int m = group.count;
    const float w = group.coupling.gain * inv_beta;
    auto add = [&](int a, int b) { fixed_.push_back({first + std::min(a, b), first + std::max(a, b), w}); };
    switch (group.coupling.topology) {
      case GroupTopology::None:
        break;
      case GroupTopology::Complete:
        for (int a = 0; a < m; ++a)
          for (int b = a + 1; b < m; ++b) add(a, b);
        break;
      case GroupTopology::Ring:
        for (int a = 0; a + 1 < m; ++a) add(a, a + 1);
        if (m > 2) add(m - 1, 0);
        break;
      case GroupTopology::Random: {
        std::mt19937_64 rng(scene.seed * 0x9E3779B97F4A7C15ull + g + 1);
        const size_t start = fixed_.size();
        if (m > 1) {
          std::uniform_int_distribution<int> pick(0, m - 2);
          for (int a = 0; a < m; ++a)
            for (int d = 0; d < group.coupling.degree; ++d) {
              int b = pick(rng);
              if (b >= a) ++b;  // uniform over the others
              add(a, b);
            }
        }
        std::sort(fixed_.begin() + long(start), fixed_.end(),
                  [](const Edge& x, const Edge& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
        fixed_.erase(std::unique(fixed_.begin() + long(start), fixed_.end(),
                                 [](const Edge& x, const Edge& y) { return x.a == y.a && x.b == y.b; }),
                     fixed_.end());
        break;
      }
    }
    first += m;
  }
  for (const CouplingPair& p : scene.coupling.pairs)
    fixed_.push_back({std::min(p.a, p.b), std::max(p.a, p.b), p.gain * inv_beta});
  radius_ = scene.coupling.radius;
  radius_weight_ = scene.coupling.gain * inv_beta;
  active_ = !fixed_.empty() || radius_ > 0.0f;
  degree_.assign(size_t(n), 0);
  graph_.offsets.assign(size_t(n) + 1, 0);
}

void CrowdCoupling::rebuild(std::span<const glm::vec2> position) {
  const size_t n = degree_.size();
  if (position.size() != n) throw std::invalid_argument("coupling: position size mismatch");
  edges_.assign(fixed_.begin(), fixed_.end());
  if (radius_ > 0.0f) {
    grid_.build(position);
    const std::span<const int32_t> order = grid_.order();
    const float r2 = radius_ * radius_;
    for (size_t i = 0; i < n; ++i) {
      const size_t first = edges_.size();
      grid_.for_each_row(position[i], radius_, [&](int32_t b, int32_t e) {
        for (int32_t k = b; k < e; ++k) {
          const int32_t j = order[size_t(k)];
          if (j <= int32_t(i)) continue;
          const glm::vec2 d = position[size_t(j)] - position[i];
          if (glm::dot(d, d) <= r2) edges_.push_back({int32_t(i), j, radius_weight_});
        }
      });
      std::sort(edges_.begin() + long(first), edges_.end(), [](const Edge& x, const Edge& y) { return x.b < y.b; });
    }
  }
  // CSR, both directions; rows in edge-list order.
  std::fill(degree_.begin(), degree_.end(), 0);
  for (const Edge& e : edges_) {
    ++degree_[size_t(e.a)];
    ++degree_[size_t(e.b)];
  }
  graph_.offsets.resize(n + 1);
  graph_.offsets[0] = 0;
  for (size_t c = 0; c < n; ++c) graph_.offsets[c + 1] = graph_.offsets[c] + degree_[c];
  graph_.neighbours.resize(size_t(graph_.offsets[n]));
  graph_.weights.resize(size_t(graph_.offsets[n]));
  for (size_t c = 0; c < n; ++c) degree_[c] = graph_.offsets[c];  // fill cursor
  for (const Edge& e : edges_) {
    graph_.neighbours[size_t(degree_[size_t(e.a)])] = e.b;
    graph_.weights[size_t(degree_[size_t(e.a)]++)] = e.w;
    graph_.neighbours[size_t(degree_[size_t(e.b)])] = e.a;
    graph_.weights[size_t(degree_[size_t(e.b)]++)] = e.w;
  }
  // Stability of the oscillator substep (stable_substep_bound, computed here without allocating:
  // the Gershgorin bound on lambda_max is twice the largest weighted degree).
  scale_ = 1.0;
  double max_degree = 0.0;
  for (size_t c = 0; c < n; ++c) {
    double d = 0.0;
    for (int32_t e = graph_.offsets[c]; e < graph_.offsets[c + 1]; ++e) d += graph_.weights[size_t(e)];
    max_degree = std::max(max_degree, d);
  }
  const double ymax2 = 2.2 * 2.2 * osc_.k;
  const double rest = osc_.alpha * (sources_ > 1 ? sources_ : 0) + osc_.lambda * (ymax2 - osc_.k);
  const double allowed = 2.78 / (2.0 * osc_.dt) - rest;  // beta lambda_max for 2 substeps of margin
  const double lmax = 2.0 * max_degree;
  if (osc_.beta > 0.0 && osc_.beta * lmax > allowed) {
    scale_ = std::clamp(allowed / (osc_.beta * lmax), 0.0, 1.0) * 0.999;
    for (float& w : graph_.weights) w = float(w * scale_);
  }
}

void CrowdCoupling::component_reports(int max_iterations, CouplingReport& r) const {
  const int n = graph_.nodes();
  std::vector<int32_t> component(size_t(n), -1), members, local(size_t(n), -1);
  CouplingGraph sub;
  for (int start = 0; start < n; ++start) {
    if (component[size_t(start)] >= 0) continue;
    // Breadth-first over the (symmetric) rows: members in visiting order, then sorted.
    members.assign(1, start);
    component[size_t(start)] = start;
    for (size_t q = 0; q < members.size(); ++q)
      for (int32_t e = graph_.offsets[size_t(members[q])]; e < graph_.offsets[size_t(members[q]) + 1]; ++e) {
        const int32_t b = graph_.neighbours[size_t(e)];
        if (component[size_t(b)] < 0) {
          component[size_t(b)] = start;
          members.push_back(b);
        }
      }
    if (members.size() < 2) {
      ++r.uncoupled;
      continue;
    }
    std::sort(members.begin(), members.end());
    for (size_t k = 0; k < members.size(); ++k) local[size_t(members[k])] = int32_t(k);
    sub.offsets.assign(1, 0);
    sub.neighbours.clear();
    sub.weights.clear();
    for (int32_t a : members) {
      for (int32_t e = graph_.offsets[size_t(a)]; e < graph_.offsets[size_t(a) + 1]; ++e) {
        sub.neighbours.push_back(local[size_t(graph_.neighbours[size_t(e)])]);
        sub.weights.push_back(graph_.weights[size_t(e)]);
      }
      sub.offsets.push_back(int32_t(sub.neighbours.size()));
    }
    const AlgebraicConnectivity ac = algebraic_connectivity(sub, max_iterations);
    r.components.push_back({int(members.size()), members.front(), ac.lambda2, ac.residual, ac.exact,
                            between_character_margin(osc_, ac.lambda2)});
  }
  std::stable_sort(r.components.begin(), r.components.end(),
                   [](const ComponentReport& a, const ComponentReport& b) { return a.size > b.size; });
  for (size_t k = 0; k < r.components.size(); ++k) {
    const double m = r.components[k].margin;
    r.min_component_margin = k == 0 ? m : std::min(r.min_component_margin, m);
    r.components_positive += m > 0.0;
  }
}

CouplingReport CrowdCoupling::report(int max_iterations) const {
  CouplingReport r;
  r.edges = int(edges_.size());
  r.weight_scale = scale_;
  r.substep_bound = stable_substep_bound(osc_, sources_, &graph_);
  if (graph_.nodes() >= 2) {
    const AlgebraicConnectivity ac = algebraic_connectivity(graph_, max_iterations);
    r.lambda2 = ac.lambda2;
    r.lambda2_residual = ac.residual;
    r.lambda2_exact = ac.exact;
  }
  r.margin = between_character_margin(osc_, r.lambda2);
  component_reports(max_iterations, r);
  return r;
}

}  // namespace crowdsynth
