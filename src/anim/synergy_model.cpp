#include "anim/synergy_model.h"

#include "anim/oscillator_network.h"

#include <cmath>
#include <cstdio>

#include "base/input_error.h"

namespace crowdsynth {
namespace {

void require(bool ok, const std::string& source, const std::string& what) {
  if (!ok) throw InputError(source + ": " + what);
}

std::string fmt_double(double v) {
  char s[32];
  std::snprintf(s, sizeof(s), "%.9g", v);
  return s;
}

// Model values (source samples, delays, style means and weights, LUT values, DOF fills): the
// learner's are within +-100 (radians, metres, samples); +-1e6 keeps their sums of products far
// from float overflow (3.4e38 would make every frame NaN and render nothing).
constexpr float kMaxModelValue = 1e6f;

bool all_finite(const std::vector<float>& v) {
  for (float x : v)
    if (!std::isfinite(x) || std::abs(x) > kMaxModelValue) return false;
  return true;
}

// One style of the model: its name, sizes, values, cycle, speed, curvature and contact phases.
void validate_style(const SynergyModel& m, size_t s, size_t learned, const std::string& source) {
  const SynergyStyle& st = m.styles[s];
  const size_t sources = m.sources;
  const std::string at = "style " + std::to_string(s) + " '" + st.name + "': ";
  require(!st.name.empty(), source, at + "empty name");
  require(m.find_style(st.name) == static_cast<int>(s), source, at + "duplicate name");
  require(st.means.size() == learned, source, at + "means: wrong size");
  require(st.weights.size() == learned * sources, source, at + "weights: wrong size");
  require(all_finite(st.means) && all_finite(st.weights), source,
          at + "values are not finite or beyond +-1e6");
  require(std::isfinite(st.cycle_duration) && st.cycle_duration > 0.2f && st.cycle_duration < 5.0f, source,
          at + "cycle duration outside 0.2..5 s");
  require(std::isfinite(st.speed) && st.speed >= 0.0f && st.speed < 10.0f, source, at + "speed outside 0..10 m/s");
  require(std::isfinite(st.curvature) && std::abs(st.curvature) <= 360.0f, source,
          at + "curvature outside -360..360 degrees per cycle");
  for (float p : {st.left_contact_begin, st.left_contact_end, st.right_contact_begin, st.right_contact_end})
    require(p >= 0.0f && p <= 1.0f, source, at + "contact phase outside 0..1");
}

// The oscillator parameters: finite, in range, and a substep below their RK4 stability bound.
void validate_oscillator(const OscillatorParams& o, uint32_t sources, const std::string& source) {
  for (double v : {o.lambda, o.k, o.w0, o.alpha, o.beta, o.dt})
    require(std::isfinite(v), source, "oscillator parameters are not finite");
  // The learner's are 1-6 (lambda, k, alpha, beta: 1/s or none; w0: rad/s); 1e4 leaves room for
  // the strong couplings a dense crowd graph needs (a 100-character ring: beta > 507).
  // lambda, k and w0 divide or set a rate, so they are at least 1e-6.
  const struct {
    const char* name;
    double value, lo;
  } params[] = {{"lambda", o.lambda, 1e-6},
                {"k", o.k, 1e-6},
                {"w0", o.w0, 1e-6},
                {"alpha", o.alpha, 0.0},
                {"beta", o.beta, 0.0}};
  for (const auto& p : params)
    require(p.value >= p.lo && p.value <= 1e4, source,
            std::string("oscillator parameters out of range: ") + p.name + " " +
                fmt_double(p.value) + " is outside [" + fmt_double(p.lo) + ", 10000]");
  // dt: below 1e-4 s (10 kHz, 83x the default's 120 Hz) a frame costs hundreds of substeps per
  // character for no visible gain (1e-9 made a 0.3 s export take 28 s); 0.1 s is ~RK4's accuracy
  // limit at the default w0.
  require(o.dt >= kMinOscillatorDt && o.dt < kMaxOscillatorDt, source,
          "oscillator dt " + fmt_double(o.dt) + " s is outside [0.0001, 0.1)");
  // One character's oscillators (no crowd graph) must be stable at the model's own substep.
  const double stable = stable_substep_bound(o, int(sources), nullptr);
  require(o.dt < stable, source,
          "oscillator dt " + fmt_double(o.dt) + " s is not below the RK4 stability bound " +
              fmt_double(stable) + " s of the model's oscillator parameters");
}

// The oscillator-state LUT: none (resolution 0, no data) or its resolution, scales and values.
void validate_lut(const SynergyLut& lut, size_t learned, size_t sources, const std::string& source) {
  if (lut.resolution > 0) {
    require(lut.resolution >= 2 && lut.resolution <= 1024, source, "LUT resolution outside 2..1024");
    // Extent and amplitude are oscillator-state scales (the learner's 1.5 and 2 for k = 1).
    require(std::isfinite(lut.extent) && lut.extent >= 1e-3f && lut.extent <= 1e3f, source,
            "LUT extent must be > 0 and in [0.001, 1000], got " + fmt_double(lut.extent));
    require(std::isfinite(lut.amplitude) && lut.amplitude >= 1e-3f && lut.amplitude <= 1e3f, source,
            "LUT amplitude must be > 0 and in [0.001, 1000], got " + fmt_double(lut.amplitude));
    require(std::isfinite(lut.period_factor) && lut.period_factor > 0.5f && lut.period_factor < 2.0f, source,
            "LUT period factor outside 0.5..2");
    require(lut.data.size() == learned * sources * lut.resolution * lut.resolution, source, "LUT: wrong size");
    require(all_finite(lut.data), source, "LUT values are not finite or beyond +-1e6");
  } else {
    require(lut.data.empty(), source, "LUT data without a resolution");
  }
}

}  // namespace

size_t SynergyModel::learned_count() const {
  size_t n = 0;
  for (const DofChannel& d : dofs) n += d.learned;
  return n;
}

int SynergyModel::find_style(const std::string& name) const {
  for (size_t i = 0; i < styles.size(); ++i)
    if (styles[i].name == name) return static_cast<int>(i);
  return -1;
}

void SynergyModel::validate(const std::string& source) const {
  try {
    skeleton.validate();
  } catch (const std::invalid_argument& e) {
    throw InputError(source + ": " + e.what());  // the message starts "skeleton: "
  }
  const int joints = skeleton.joint_count();
  for (int j = 0; j < joints; ++j) {
    const glm::vec3& o = skeleton.offsets[j];
    require(std::isfinite(o.x) && std::isfinite(o.y) && std::isfinite(o.z) && glm::length(o) < 10.0f, source,
            "skeleton: joint '" + skeleton.names[j] + "' offset is not finite or longer than 10 m");
  }
  require(!dofs.empty(), source, "no DOFs");
  for (size_t i = 0; i < dofs.size(); ++i) {
    const DofChannel& d = dofs[i];
    const std::string at = "DOF " + std::to_string(i) + ": ";
    require(static_cast<uint8_t>(d.kind) <= 2, source, at + "unknown kind");
    require(d.joint >= 0 && d.joint < joints, source, at + "joint index out of range");
    require(d.axis <= 2, source, at + "axis out of range");
    require(std::isfinite(d.fill) && std::abs(d.fill) <= kMaxModelValue, source,
            at + "fill value is not finite or beyond +-1e6");
  }
  const size_t learned = learned_count();
  require(learned > 0, source, "no learned DOFs");
  require(sources >= 1 && sources <= 64, source, "source count " + std::to_string(sources) + " outside 1..64");
  require(samples >= 4 && samples <= 4096, source, "samples per cycle " + std::to_string(samples) + " outside 4..4096");
  require(source_samples.size() == size_t(sources) * samples, source, "source samples: wrong size");
  require(all_finite(source_samples), source, "source samples are not finite or beyond +-1e6");
  require(delays.size() == learned * sources, source, "delays: wrong size");
  require(all_finite(delays), source, "delays are not finite or beyond +-1e6");
  require(!styles.empty(), source, "no styles");
  for (size_t s = 0; s < styles.size(); ++s) validate_style(*this, s, learned, source);
  validate_oscillator(oscillator, sources, source);
  validate_lut(lut, learned, sources, source);
}

}  // namespace crowdsynth
