#include "app/scene_run.h"

#include <algorithm>

#include "anim/humanoid_mesh.h"
#include "anim/mesh_lod.h"
#include "gpu/gpu_crowd_animation.h"
#include "render/animated_crowd_renderer.h"
#include "render/offscreen_renderer.h"
#include "crowd/scene_bodies.h"
#include "crowd/scene_runner.h"
#include "io/input_error.h"
#include "io/model_file.h"

namespace crowdsynth {

SynergyModel load_model_or_default(const std::string& path) {
  return path.empty() ? decode_model(default_model_bytes(), "embedded default model") : load_model(path);
}

Scene load_scene_or_default(const std::string& path, const SynergyModel& model, int count) {
  Scene scene;
  if (path.empty()) {
    const std::span<const uint8_t> bytes = default_scene_bytes();
    scene = parse_scene(std::string(bytes.begin(), bytes.end()), "embedded default scene", style_names(model));
  } else {
    scene = load_scene(path, style_names(model));
  }
  if (count > 0) scale_scene(scene, count);
  return scene;
}

namespace {

// Piecewise-linear camera keys (held before the first and after the last).
Camera camera_at(const std::vector<CameraKey>& keys, double t) {
  size_t k = 0;
  while (k + 1 < keys.size() && keys[k + 1].t <= t) ++k;
  CameraKey a = keys[k], b = k + 1 < keys.size() ? keys[k + 1] : keys[k];
  const float u = b.t > a.t ? float(std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0)) : 0.0f;
  Camera c;
  c.position = glm::mix(a.position, b.position, u);
  c.target = glm::mix(a.target, b.target, u);
  return c;
}

}  // namespace

namespace {

glm::vec3 centroid_of(const CrowdSimulation& sim) {
  glm::vec2 sum(0.0f);
  for (const glm::vec2& p : sim.positions()) sum += p;
  sum /= float(std::max(1, sim.count()));
  return glm::vec3(sum.x, 0.0f, sum.y);
}

float extent_of(const CrowdSetup& setup) {
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (const CharacterControl& c : setup.controls) {
    lo = glm::min(lo, c.position);
    hi = glm::max(hi, c.position);
  }
  return std::max(2.0f, std::max(hi.x - lo.x, hi.y - lo.y));
}

}  // namespace

RenderScene make_gpu_scene_render(const vk::Context& ctx, const std::string& scene_path, const std::string& model_path,
                                  int count) {
  struct Data {
    SynergyModel model;
    Scene scene;
    std::unique_ptr<SceneRunner> runner;
    GpuCrowdAnimation* animation = nullptr;
    SceneBodies bodies;
    std::vector<CrowdMesh> meshes;  // per body type; textures point into bodies.textures
    std::vector<gpu::InstanceData> tints;
    std::unique_ptr<AnimatedCrowdRenderer> renderer;
  };
  auto data = std::make_shared<Data>();
  data->model = load_model_or_default(model_path);
  data->scene = load_scene_or_default(scene_path, data->model, count);
  RenderScene s;
  s.mesh = make_humanoid_mesh(data->model.skeleton);
  data->bodies = make_scene_bodies(data->scene, data->model, s.mesh);
  for (size_t t = 0; t < data->bodies.meshes.size(); ++t)
    data->meshes.push_back({build_mesh_lods(data->bodies.meshes[t]), &data->bodies.textures[t]});
  Data* d = data.get();
  SimulationOptions options;
  options.feedback_lag = 1;
  data->runner = std::make_unique<SceneRunner>(
      data->scene, data->model, /*measure=*/false, options,
      [&ctx, d](const CrowdSetup& setup, std::span<const glm::mat4> inverse_bind) -> std::unique_ptr<CrowdAnimation> {
        (void)inverse_bind;  // the humanoid's, also in d->bodies (type 0)
        auto a = std::make_unique<GpuCrowdAnimation>(ctx, d->model, d->bodies.bodies, setup.controls, setup.blends,
                                                     setup.phase);
        d->animation = a.get();
        return a;
      });
  s.joint_count = data->model.skeleton.joint_count();
  s.count = data->scene.count();
  const CrowdSetup& setup = data->runner->setup();
  for (size_t i = 0; i < setup.tint_upper.size(); ++i) data->tints.push_back({setup.tint_upper[i], setup.tint_lower[i]});
  s.crowd_extent = extent_of(setup);
  s.description = "scene " + (data->scene.name.empty() ? data->scene.source : data->scene.name) + " (" +
                  std::to_string(data->scene.duration) + " s, GPU animation, culling and LOD)";
  if (!data->scene.camera.empty()) {
    const std::vector<CameraKey>* keys = &data->scene.camera;
    s.camera_path = [keys](double t) { return camera_at(*keys, t); };
  }
  RenderScene framing;  // camera() and camera_path only
  framing.crowd_extent = s.crowd_extent;
  framing.camera_path = s.camera_path;
  s.submit = [&ctx, d, framing](OffscreenRenderer& r, double t) {
    d->runner->run_until(t);
    if (!d->renderer)
      d->renderer = std::make_unique<AnimatedCrowdRenderer>(ctx, r.crowd(), d->meshes, *d->animation, d->tints,
                                                            r.crowd_desc());
    const Camera camera = framing.camera_path ? framing.camera_path(t) : framing.camera(centroid_of(d->runner->simulation()));
    const SceneLook look;
    d->renderer->set_frame(r.slot(), camera, r.width(), r.height(), look);
    FramePasses passes;
    passes.compute = [d](VkCommandBuffer cmd, uint32_t slot, vk::TimestampPool& ts) {
      // The animation ran in its own submissions (one per simulation step): no pass here.
      for (uint32_t k = kStampOscillators; k <= kStampPosed; ++k) ts.write(cmd, k, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT);
      d->renderer->record_cull(cmd, slot);
      ts.write(cmd, kStampCulled, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
    };
    passes.shadow = [d](VkCommandBuffer cmd, uint32_t slot) { d->renderer->draw_shadow(cmd, slot); };
    passes.draw = [d](VkCommandBuffer cmd, uint32_t slot) { d->renderer->draw(cmd, slot); };
    r.submit_frame(look, passes);
  };
  s.advance = [d](double t) { d->runner->run_until(t); };
  s.owner = data;
  return s;
}

RenderScene make_scene_render(const std::string& scene_path, const std::string& model_path, int count) {
  struct Data {
    SynergyModel model;
    Scene scene;
    std::unique_ptr<SceneRunner> runner;
  };
  auto data = std::make_shared<Data>();
  data->model = load_model_or_default(model_path);
  data->scene = load_scene_or_default(scene_path, data->model, count);
  for (size_t g = 0; g < data->scene.groups.size(); ++g)
    if (!data->scene.groups[g].character.empty())
      throw InputError(data->scene.source + ": groups[" + std::to_string(g) +
                       "].character: characters other than the procedural humanoid need --animation gpu");
  data->runner = std::make_unique<SceneRunner>(data->scene, data->model, /*measure=*/false);
  RenderScene s;
  s.mesh = make_humanoid_mesh(data->model.skeleton);
  s.joint_count = data->model.skeleton.joint_count();
  s.count = data->scene.count();
  s.crowd_extent = extent_of(data->runner->setup());
  s.description = "scene " + (data->scene.name.empty() ? data->scene.source : data->scene.name) + " (" +
                  std::to_string(data->scene.duration) + " s, CPU animation)";
  SceneRunner* runner = data->runner.get();
  s.evaluate = [runner](double t, std::span<gpu::SkinMatrix> out) {
    runner->run_until(t);
    const auto skins = runner->cpu_animation()->skin_matrices();
    std::copy(skins.begin(), skins.end(), out.begin());
    return centroid_of(runner->simulation());
  };
  s.write_instances = [runner](std::span<gpu::InstanceData> out) {
    const CrowdSetup& setup = runner->setup();
    for (size_t i = 0; i < setup.tint_upper.size(); ++i) {
      out[i].tint_upper = setup.tint_upper[i];
      out[i].tint_lower = setup.tint_lower[i];
    }
  };
  if (!data->scene.camera.empty()) {
    const std::vector<CameraKey>* keys = &data->scene.camera;
    s.camera_path = [keys](double t) { return camera_at(*keys, t); };
  }
  s.owner = data;
  return s;
}

}  // namespace crowdsynth
