#include "app/walk_choice.h"

#include <cmath>
#include <exception>
#include <sstream>

#include <cstdio>

#include "anim/humanoid_mesh.h"
#include "anim/walk_ground.h"
#include "base/input_error.h"

namespace crowdsynth {
namespace {

std::string style_list(const SynergyModel& m) {
  std::string known;
  for (const SynergyStyle& s : m.styles) known += (known.empty() ? "" : ", ") + s.name;
  return known;
}

int style_index(const SynergyModel& m, const std::string& name) {
  const int s = m.find_style(name);
  if (s < 0)
    throw InputError("unknown style '" + name + "' (the model has: " + style_list(m) + ")");
  return s;
}

// "--blend name=w,name=w": weights >= 0 (finite), each style at most once, not all zero.
std::vector<float> parse_blend(const SynergyModel& m, const std::string& text) {
  std::vector<float> blend(m.styles.size(), 0.0f);
  std::vector<bool> seen(m.styles.size(), false);
  std::stringstream list(text);
  int terms = 0;
  for (std::string term; std::getline(list, term, ',');) {
    const size_t eq = term.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == term.size())
      throw InputError("--blend: '" + term +
                       "' is not name=weight (e.g. --blend straight=0.7,angry=0.3)");
    const int s = style_index(m, term.substr(0, eq));
    const std::string value = term.substr(eq + 1);
    size_t used = 0;
    double w = 0.0;
    try {
      w = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || !std::isfinite(w) || w < 0.0)
      throw InputError("--blend: weight '" + value + "' of style '" + term.substr(0, eq) +
                       "' is not a finite number >= 0");
    if (seen[s]) throw InputError("--blend: style '" + term.substr(0, eq) + "' is given twice");
    seen[s] = true;
    blend[s] = static_cast<float>(w);
    ++terms;
  }
  if (terms == 0) throw InputError("--blend: no name=weight terms in '" + text + "'");
  float total = 0.0f;
  for (float w : blend) total += w;
  if (!(total > 0.0f)) throw InputError("--blend: the weights sum to 0");
  return blend;
}

}  // namespace

WalkChoice choose_walk(const SynergyModel& model, const std::string& style,
                       const std::string& blend, const std::string& drive) {
  WalkChoice w;
  w.blend.assign(model.styles.size(), 0.0f);
  if (!blend.empty()) {
    w.blend = parse_blend(model, blend);
    w.description = "blend " + blend;
  } else {
    const int s = style.empty() ? 0 : style_index(model, style);
    w.blend[s] = 1.0f;
    w.description = "style " + model.styles[s].name;
  }
  w.drive =
      model.lut.resolution > 0 ? SynergyCrowd::Drive::Oscillators : SynergyCrowd::Drive::Phase;
  if (drive == "phase") w.drive = SynergyCrowd::Drive::Phase;
  if (drive == "oscillators") {
    if (model.lut.resolution == 0)
      throw InputError("--drive oscillators: the model has no baked LUT (use --drive phase)");
    w.drive = SynergyCrowd::Drive::Oscillators;
  }
  return w;
}

void print_walk_ground(const SynergyModel& model, const SynthesizedWalk& walk, const std::string& label) {
  try {
    const SkinnedMesh mesh = make_humanoid_mesh(model.skeleton);
    std::printf("%s", walk_ground_summary(measure_walk_ground(model, mesh, walk, label)).c_str());
  } catch (const std::exception& e) {
    std::printf("feet (skinned mesh): not measured (%s)\n", e.what());
  }
}

}  // namespace crowdsynth
