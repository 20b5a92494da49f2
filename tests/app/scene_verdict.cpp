// scene_verdict MODEL FILE...: the scene parser's verdict on each FILE, one line each on stdout:
// "accepted FILE" or "refused FILE: MESSAGE". A file is accepted when load_scene (with MODEL's
// style names, MODEL a model file) and make_crowd_setup (placement) take it, as `crowdsynth
// simulate` and `render` do before anything else; character files, Vulkan and the simulation are
// left out, so the verdict is the scene format's alone. scene_schema.sh compares it with the
// JSON Schema's. Exit 0 when every file got a verdict, 1 when MODEL cannot be read.
#include <cstdio>
#include <exception>
#include <string>

#include "base/input_error.h"
#include "crowd/crowd_setup.h"
#include "crowd/scene.h"
#include "crowd/scene_runner.h"
#include "io/model_file.h"

int main(int argc, char** argv) {
  using namespace crowdsynth;
  if (argc < 2) {
    std::fprintf(stderr, "usage: scene_verdict MODEL FILE...\n");
    return 1;
  }
  SynergyModel model;
  try {
    model = load_model(argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scene_verdict: %s\n", e.what());
    return 1;
  }
  const std::vector<std::string> styles = style_names(model);
  for (int i = 2; i < argc; ++i) {
    try {
      const Scene scene = load_scene(argv[i], styles);
      (void)make_crowd_setup(scene, model);
      std::printf("accepted %s\n", argv[i]);
    } catch (const InputError& e) {
      std::printf("refused %s: %s\n", argv[i], e.what());
    }
  }
  return 0;
}
