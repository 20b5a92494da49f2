#pragma once
// Shared helpers of the crowd tests: the default model and scenes built from JSON text.
#include <string>

#include "crowd/scene.h"
#include "crowd/scene_runner.h"
#include "io/model_file.h"
#include "support/test_data.h"

namespace crowdsynth::test {

inline const SynergyModel& default_model() {
  static const SynergyModel model = load_model(source_dir() / "assets" / "default_model.csm");
  return model;
}
inline Scene scene_from(const std::string& json, const std::string& name = "test.json") {
  return parse_scene(json, name, style_names(default_model()));
}
inline Scene shipped_scene(const std::string& name) {
  return load_scene(source_dir() / "assets" / "scenes" / (name + ".json"), style_names(default_model()));
}

}  // namespace crowdsynth::test
