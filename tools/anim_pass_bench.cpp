// The three GPU crowd animation passes alone (src/gpu/gpu_crowd_animation.h: oscillators, mix,
// FK), without the renderer that `crowdsynth bench` also runs: a crowd of the default model in a
// grid of every style (as bench), each step of 1/60 s submitted and waited for, the passes'
// timestamps read back. Prints the median, minimum and maximum per pass. With --styles 2 every
// character morphs between its style and the next one (the blend row has two non-zero weights);
// --types 2 gives every other character a second body type (its own joint table); --plants 1 or 2
// plants one or both feet of every character (CharacterControl::plant, the legs' IK in the FK
// pass) 3 cm ahead of where the model puts the ankle at the start, as a walking scene plants its
// stance foot; --clear 1 gives every unplanted foot the full swing clearance
// (CharacterControl::plant's `clear`, the toe-up turn in the FK pass), as a walking scene gives a
// swinging foot.
// Usage: anim_pass_bench [--characters N] [--steps N] [--warmup N] [--styles 1|2] [--types 1|2]
//   [--plants 0|1|2] [--clear 0|1] [--device NAME]; defaults: 100000 characters, 30 steps after 3
//   warm-up steps, 1 style, 1 type, no plants, no clearance.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <vector>

#include "anim/humanoid_mesh.h"
#include "anim/synergy_crowd.h"
#include "app/scene_run.h"
#include "gpu/gpu_crowd_animation.h"
#include "soak_common.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/timestamps.h"

using namespace crowdsynth;
using namespace crowdsynth::soak;

namespace {

// CPU time of the whole process (every lavapipe worker thread), milliseconds.
double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

int run(int argc, char** argv) {
  check_args(
      argc, argv, "anim_pass_bench",
      "anim_pass_bench [--characters N] [--steps N] [--warmup N] [--styles 1|2] [--types 1|2] "
      "[--plants 0|1|2] [--clear 0|1] [--device NAME]:\n"
      "per-pass GPU times of the crowd animation (oscillators, mix, FK), medians over the steps",
      {"--characters", "--steps", "--warmup", "--styles", "--types", "--plants", "--clear", "--device"},
      {"--characters", "--steps", "--warmup", "--styles", "--types", "--plants", "--clear"});
  const int characters = static_cast<int>(arg(argc, argv, "--characters", 100000));
  const int steps = static_cast<int>(arg(argc, argv, "--steps", 30));
  const int warmup = static_cast<int>(arg(argc, argv, "--warmup", 3));
  const long blend_styles = arg(argc, argv, "--styles", 1);
  const long types = arg(argc, argv, "--types", 1);
  const long plants = arg(argc, argv, "--plants", 0);
  const long clear = arg(argc, argv, "--clear", 0);
  if (characters < 1 || steps < 1 || (blend_styles != 1 && blend_styles != 2) ||
      (types != 1 && types != 2) || plants < 0 || plants > 2 || (clear != 0 && clear != 1)) {
    std::fprintf(stderr,
                 "anim_pass_bench: --characters and --steps must be >= 1, --styles and --types 1 or 2, "
                 "--plants 0, 1 or 2, --clear 0 or 1\n");
    return 2;
  }
  const SynergyModel model = load_model_or_default("");
  vk::ContextOptions options;
  options.device_name = arg_text(argc, argv, "--device", "");
  vk::Context ctx(vk::options_from_environment(options));

  std::vector<int> styles;
  for (size_t s = 0; s < model.styles.size(); ++s) styles.push_back(static_cast<int>(s));
  std::vector<SynergyWalker> walkers = synergy_grid(model, characters, styles, 7);
  if (blend_styles == 2)
    for (SynergyWalker& w : walkers) {
      const auto first = std::find(w.blend.begin(), w.blend.end(), 1.0f) - w.blend.begin();
      w.blend[(first + 1) % w.blend.size()] = 1.0f;
    }
  const CrowdStart start = crowd_start(model, walkers);
  const SkinnedMesh mesh = make_humanoid_mesh(model.skeleton);
  CrowdBodies bodies = uniform_bodies(mesh_body_type(model.skeleton, mesh), start.controls.size());  // as scenes wear it
  if (types == 2) {
    BodyType other = bodies.types[0];
    for (glm::vec3& o : other.skeleton.offsets) o *= 0.9f;
    bodies.types.push_back(other);
    for (size_t c = 1; c < bodies.characters.size(); c += 2) bodies.characters[c].type = 1;
  }
  GpuCrowdAnimation anim(ctx, model, bodies, start.controls, start.blends, start.phase);
  for (int c = 0; c < characters && clear > 0; ++c)
    for (FootPlant& p : anim.controls()[size_t(c)].plant) p.clear = 1.0f;
  for (int c = 0; c < characters && plants > 0; ++c) {
    CharacterControl& ctl = anim.controls()[size_t(c)];
    const CharacterFeedback& fb = anim.feedback()[size_t(c)];
    const glm::vec3 feet[2] = {fb.left_foot, fb.right_foot};
    const float cs = std::cos(ctl.heading), sn = std::sin(ctl.heading);
    for (int f = 0; f < plants; ++f) {
      const glm::vec3 a = feet[f] + glm::vec3(0.0f, 0.0f, 0.03f);
      ctl.plant[f] = FootPlant{ctl.position + glm::vec2(cs * a.x + sn * a.z, -sn * a.x + cs * a.z), 1.0f, 0.0f};
    }
  }

  vk::TimestampPool ts(ctx, 4);
  std::array<std::vector<double>, 3> ms;
  std::vector<double> cpu_ms;
  for (int i = 0; i < warmup + steps; ++i) {
    const double cpu0 = process_cpu_ms();
    vk::submit_one_shot(ctx, [&](VkCommandBuffer cmd) {
      ts.reset(cmd);
      ts.write(cmd, 0, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
      anim.record_step(cmd, 0, 1.0 / 60.0, &ts, 1);
    });
    const std::vector<double> ns = ts.read_ns(ctx, 4);
    const double cpu = process_cpu_ms() - cpu0;
    if (i < warmup) continue;
    cpu_ms.push_back(cpu);
    for (int p = 0; p < 3; ++p) ms[p].push_back((ns[p + 1] - ns[p]) * 1e-6);
  }
  std::printf(
      "anim_pass_bench: %d characters, %ld style(s) per character, %ld body type(s), %ld planted "
      "foot/feet, swing clearance %s, %d steps of 1/60 s on %s\n",
      characters, blend_styles, types, plants, clear ? "on" : "off", steps, ctx.info().name.c_str());
  std::printf("| pass | median ms | min ms | max ms |\n|---|---:|---:|---:|\n");
  const char* names[3] = {"oscillators", "mix", "FK"};
  double total = 0.0;
  for (int p = 0; p < 3; ++p) {
    total += median(ms[p]);
    std::printf("| %s | %.2f | %.2f | %.2f |\n", names[p], median(ms[p]),
                *std::min_element(ms[p].begin(), ms[p].end()),
                *std::max_element(ms[p].begin(), ms[p].end()));
  }
  std::printf("| sum of medians | %.2f | | |\n", total);
  // Contention-proof: CPU time does not count the time the workers wait for a core.
  std::printf("| process CPU time per step (all threads) | %.2f | %.2f | %.2f |\n", median(cpu_ms),
              *std::min_element(cpu_ms.begin(), cpu_ms.end()),
              *std::max_element(cpu_ms.begin(), cpu_ms.end()));
  std::printf("GPU state per character: %zu bytes\n",
              GpuCrowdAnimation::gpu_state_bytes_per_character(model, 2));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "anim_pass_bench: error: %s\n", e.what());
    return 1;
  }
}
