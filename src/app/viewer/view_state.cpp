#include "app/viewer/view_state.h"

#include <cstdio>

#include "io/atomic_file.h"

namespace crowdsynth {
namespace {

std::string num(double v) {
  char s[32];
  std::snprintf(s, sizeof(s), "%.6g", v);
  return s;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char e[8];
      std::snprintf(e, sizeof(e), "\\u%04x", c);
      out += e;
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string view_state_json(const CrowdSimulation& sim, const std::vector<std::string>& styles,
                            const ViewControls& controls, int64_t frames) {
  const Scene& scene = sim.scene();
  const CameraController& cam = controls.camera();
  std::string j = "{\n";
  j += "  \"frames\": " + std::to_string(frames) + ",\n";
  j += "  \"time\": " + num(sim.time()) + ",\n";
  j += std::string("  \"paused\": ") + (controls.paused() ? "true" : "false") + ",\n";
  j += "  \"time_scale\": " + num(controls.time_scale()) + ",\n";
  j += "  \"selected_group\": " + std::to_string(controls.selected_group()) + ",\n";
  j += "  \"camera\": {\"target\": [" + num(cam.target().x) + ", " + num(cam.target().y) + ", " + num(cam.target().z) +
       "], \"distance\": " + num(cam.distance()) + ", \"azimuth\": " + num(cam.azimuth_degrees()) +
       ", \"elevation\": " + num(cam.elevation_degrees()) + "},\n";
  j += "  \"groups\": [";
  for (size_t g = 0; g < scene.groups.size(); ++g) {
    glm::vec2 sum(0.0f);
    int n = 0;
    for (int c = 0; c < sim.count(); ++c)
      if (sim.setup().group_of[size_t(c)] == int(g)) {
        sum += sim.positions()[size_t(c)];
        ++n;
      }
    if (n > 0) sum /= float(n);
    const std::optional<glm::vec2> goal = sim.group_goal(int(g));
    j += g ? ",\n    " : "\n    ";
    j += "{\"name\": " + quoted(scene.groups[g].name) + ", \"count\": " + std::to_string(n) + ", \"centroid\": [" +
         num(sum.x) + ", " + num(sum.y) + "], \"goal\": " +
         (goal ? "[" + num(goal->x) + ", " + num(goal->y) + "]" : std::string("null")) + ", \"blend\": {";
    const std::span<const float> blend = sim.group_blend(int(g));
    for (size_t s = 0; s < styles.size(); ++s) j += (s ? ", " : "") + quoted(styles[s]) + ": " + num(blend[s]);
    j += "}}";
  }
  j += "\n  ]\n}\n";
  return j;
}

void write_view_state(const std::filesystem::path& path, const CrowdSimulation& sim,
                      const std::vector<std::string>& styles, const ViewControls& controls, int64_t frames) {
  const std::string j = view_state_json(sim, styles, controls, frames);
  write_file_atomic(path, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(j.data()), j.size()));
}

}  // namespace crowdsynth
