#include "anim/synergy_model.h"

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

bool all_finite(const std::vector<float>& v) {
  for (float x : v)
    if (!std::isfinite(x)) return false;
  return true;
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
    require(std::isfinite(d.fill), source, at + "fill value is not finite");
  }
  const size_t learned = learned_count();
  require(learned > 0, source, "no learned DOFs");
  require(sources >= 1 && sources <= 64, source, "source count " + std::to_string(sources) + " outside 1..64");
  require(samples >= 4 && samples <= 4096, source, "samples per cycle " + std::to_string(samples) + " outside 4..4096");
  require(source_samples.size() == size_t(sources) * samples, source, "source samples: wrong size");
  require(all_finite(source_samples), source, "source samples are not finite");
  require(delays.size() == learned * sources, source, "delays: wrong size");
  require(all_finite(delays), source, "delays are not finite");
  require(!styles.empty(), source, "no styles");
  for (size_t s = 0; s < styles.size(); ++s) {
    const SynergyStyle& st = styles[s];
    const std::string at = "style " + std::to_string(s) + " '" + st.name + "': ";
    require(!st.name.empty(), source, at + "empty name");
    require(find_style(st.name) == static_cast<int>(s), source, at + "duplicate name");
    require(st.means.size() == learned, source, at + "means: wrong size");
    require(st.weights.size() == learned * sources, source, at + "weights: wrong size");
    require(all_finite(st.means) && all_finite(st.weights), source, at + "values are not finite");
    require(std::isfinite(st.cycle_duration) && st.cycle_duration > 0.2f && st.cycle_duration < 5.0f, source,
            at + "cycle duration outside 0.2..5 s");
    require(std::isfinite(st.speed) && st.speed >= 0.0f && st.speed < 10.0f, source, at + "speed outside 0..10 m/s");
    require(std::isfinite(st.curvature), source, at + "curvature is not finite");
    for (float p : {st.left_contact_begin, st.left_contact_end, st.right_contact_begin, st.right_contact_end})
      require(p >= 0.0f && p <= 1.0f, source, at + "contact phase outside 0..1");
  }
  const OscillatorParams& o = oscillator;
  for (double v : {o.lambda, o.k, o.w0, o.alpha, o.beta, o.dt})
    require(std::isfinite(v), source, "oscillator parameters are not finite");
  require(o.lambda > 0 && o.k > 0 && o.w0 > 0 && o.alpha >= 0 && o.beta >= 0, source,
          "oscillator parameters out of range");
  // dt: below 1e-4 s (10 kHz, 83x the default's 120 Hz) a frame costs hundreds of substeps per
  // character for no visible gain (1e-9 made a 0.3 s export take 28 s); 0.1 s is ~RK4's accuracy
  // limit at the default w0.
  require(o.dt >= kMinOscillatorDt && o.dt < kMaxOscillatorDt, source,
          "oscillator dt " + fmt_double(o.dt) + " s is outside [0.0001, 0.1)");
  if (lut.resolution > 0) {
    require(lut.resolution >= 2 && lut.resolution <= 1024, source, "LUT resolution outside 2..1024");
    require(std::isfinite(lut.extent) && lut.extent > 0, source, "LUT extent must be > 0");
    require(std::isfinite(lut.amplitude) && lut.amplitude > 0, source, "LUT amplitude must be > 0");
    require(std::isfinite(lut.period_factor) && lut.period_factor > 0.5f && lut.period_factor < 2.0f, source,
            "LUT period factor outside 0.5..2");
    require(lut.data.size() == learned * sources * lut.resolution * lut.resolution, source, "LUT: wrong size");
    require(all_finite(lut.data), source, "LUT values are not finite");
  } else {
    require(lut.data.empty(), source, "LUT data without a resolution");
  }
}

}  // namespace crowdsynth
