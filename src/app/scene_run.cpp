#include "app/scene_run.h"

#include <algorithm>
#include <cmath>

#include "anim/humanoid_mesh.h"
#include "anim/mesh_lod.h"
#include "base/input_error.h"
#include "crowd/crowd_setup.h"
#include "crowd/scene_bodies.h"
#include "crowd/scene_runner.h"
#include "gpu/gpu_crowd_animation.h"
#include "io/crowd_state.h"
#include "io/input_file.h"
#include "io/model_file.h"
#include "io/readable_number.h"
#include "render/animated_crowd_renderer.h"
#include "render/animated_passes.h"
#include "render/offscreen_renderer.h"
#include "vk/context.h"

namespace crowdsynth {

SynergyModel load_model_or_default(const std::string& path) {
  if (path.empty()) return decode_model(default_model_bytes(), "embedded default model");
  SynergyModel model = load_model(path);
  // Every command that loads a model this way draws or exports its humanoid body: a skeleton the
  // body cannot be built for is refused here, naming the file, not later by a mesh builder.
  (void)make_humanoid_mesh(model.skeleton, path);
  return model;
}

void check_gpu_crowd_fits(const vk::Context& ctx, const SynergyModel& model, uint64_t characters,
                          const std::string& flag) {
  const uint64_t limit = GpuCrowdAnimation::max_characters(ctx, model);
  if (characters > limit)
    throw InputError(flag + ": " + std::to_string(characters) + " characters, at most " + std::to_string(limit) +
                     " fit this device (" + std::to_string(ctx.info().max_storage_buffer_range >> 20) +
                     " MiB storage-buffer range; the GPU animation's per-character buffers)");
}

Scene load_scene_or_default(const std::string& path, const SynergyModel& model, int count) {
  Scene scene;
  if (path.empty()) {
    const std::span<const uint8_t> bytes = default_scene_bytes();
    scene = parse_scene(std::string(bytes.begin(), bytes.end()), "embedded default scene", style_names(model));
  } else {
    scene = load_scene(path, style_names(model));
  }
  if (count > 0) {
    try {
      scale_scene(scene, count);
    } catch (const InputError& e) {  // a rescaled scene's limits are --count's doing: say so
      throw InputError("--count " + std::to_string(count) + ": " + e.what());
    }
  }
  return scene;
}

ScenePrecheck precheck_scene(const std::string& scene_path, const std::string& model_path,
                             int count) {
  const SynergyModel model = load_model_or_default(model_path);
  const Scene scene = load_scene_or_default(scene_path, model, count);
  try {
    (void)make_crowd_setup(scene, model);
  } catch (const InputError& e) {
    if (count > 0) throw InputError("--count " + std::to_string(count) + ": " + e.what());
    throw;
  }
  return {scene.count(), model.skeleton.joint_count()};
}

namespace {

Camera to_camera(const CameraPose& p) {
  Camera c;
  c.position = p.position;
  c.target = p.target;
  c.fov_y_degrees = p.fov_y_degrees;
  return c;
}

std::vector<uint8_t> file_bytes(const std::string& path) {
  return read_input_bytes(path, "file", uintmax_t{1} << 30);  // a model or scene (their loaders' limits are lower)
}

}  // namespace

uint64_t model_fingerprint(const std::string& path) {
  return path.empty() ? fnv1a64(default_model_bytes()) : fnv1a64(file_bytes(path));
}

uint64_t scene_fingerprint(const std::string& path, int count) {
  const uint64_t h = path.empty() ? fnv1a64(default_scene_bytes()) : fnv1a64(file_bytes(path));
  const std::string c = std::to_string(count);
  return fnv1a64(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(c.data()), c.size()), h);
}

namespace {

glm::vec3 centroid_of(const CrowdSimulation& sim) {
  glm::vec2 sum(0.0f);
  for (const glm::vec2& p : sim.positions()) sum += p;
  sum /= float(std::max(1, sim.count()));
  return glm::vec3(sum.x, 0.0f, sum.y);
}

}  // namespace

SceneCameraRig::SceneCameraRig(const Scene& scene, const CrowdSetup& setup)
    : spec_(scene.camera), crowd_extent_(formation_extent(setup)) {
  if (!spec_.follow) return;
  const int c = spec_.follow_spec.character;
  if (c >= setup.count())
    throw InputError(scene.source + ": camera.follow.character: " + std::to_string(c) + " is not in the scene (" +
                     std::to_string(setup.count()) + " characters" + ")");
  follow_.emplace(spec_.follow_spec, setup.controls[size_t(c)].position);
}

void SceneCameraRig::step(double dt, std::span<const glm::vec2> positions) {
  if (follow_) follow_->step(dt, positions[size_t(spec_.follow_spec.character)]);
}

Camera SceneCameraRig::at(double t, std::span<const glm::vec2> positions) const {
  if (!spec_.keys.empty()) return to_camera(camera_keys_at(spec_.keys, spec_.interpolation, t));
  if (follow_) return to_camera(follow_->pose());
  glm::vec2 sum(0.0f);
  for (const glm::vec2& p : positions) sum += p;
  sum /= float(std::max<size_t>(1, positions.size()));
  RenderScene framing;
  framing.crowd_extent = crowd_extent_;
  return framing.camera(glm::vec3(sum.x, 0.0f, sum.y));
}

void run_scene_until(SceneRunner& runner, SceneCameraRig& rig, double t) {
  const double dt = runner.simulation().scene().dt;
  while (runner.simulation().time() + 1e-9 < t) {
    runner.step();
    rig.step(dt, runner.simulation().positions());
  }
}

std::unique_ptr<GpuSceneRun> make_gpu_scene_run(const vk::Context& ctx, const std::string& scene_path,
                                                const std::string& model_path, int count) {
  auto run = std::make_unique<GpuSceneRun>();
  run->model = load_model_or_default(model_path);
  run->scene = load_scene_or_default(scene_path, run->model, count);
  run->bodies = make_scene_bodies(run->scene, run->model, make_humanoid_mesh(run->model.skeleton));
  GpuSceneRun* d = run.get();
  SimulationOptions options;
  options.feedback_lag = 1;
  run->runner = std::make_unique<SceneRunner>(
      run->scene, run->model, /*measure=*/false, options,
      [&ctx, d](const CrowdSetup& setup, std::span<const glm::mat4> inverse_bind) -> std::unique_ptr<CrowdAnimation> {
        (void)inverse_bind;  // the humanoid's, also in d->bodies (type 0)
        auto a = std::make_unique<GpuCrowdAnimation>(ctx, d->model, d->bodies.bodies, setup.controls, setup.blends,
                                                     setup.phase);
        d->animation = a.get();
        return a;
      });
  run->rig = std::make_unique<SceneCameraRig>(run->scene, run->runner->setup());
  return run;
}

RenderScene make_gpu_scene_render(const vk::Context& ctx, const std::string& scene_path, const std::string& model_path,
                                  int count) {
  struct Data {
    std::unique_ptr<GpuSceneRun> run;
    std::vector<CrowdMesh> meshes;  // per body type; textures point into run->bodies.textures
    std::vector<gpu::InstanceData> tints;
    std::unique_ptr<AnimatedCrowdRenderer> renderer;
  };
  auto data = std::make_shared<Data>();
  data->run = make_gpu_scene_run(ctx, scene_path, model_path, count);
  Data* d = data.get();
  GpuSceneRun& run = *data->run;
  RenderScene s;
  s.mesh = make_humanoid_mesh(run.model.skeleton);
  for (size_t t = 0; t < run.bodies.meshes.size(); ++t)
    data->meshes.push_back({build_mesh_lods(run.bodies.meshes[t]), &run.bodies.textures[t]});
  s.joint_count = run.model.skeleton.joint_count();
  s.count = run.scene.count();
  const CrowdSetup& setup = run.runner->setup();
  for (size_t i = 0; i < setup.tint_upper.size(); ++i) data->tints.push_back({setup.tint_upper[i], setup.tint_lower[i]});
  s.crowd_extent = formation_extent(setup);
  s.description = "scene " + (run.scene.name.empty() ? run.scene.source : run.scene.name) + " (" +
                  readable_number(run.scene.duration) + " s, GPU animation, culling and LOD)";
  s.submit = [&ctx, d](OffscreenRenderer& r, double t) {
    d->run->run_until(t);
    if (!d->renderer)
      d->renderer = std::make_unique<AnimatedCrowdRenderer>(ctx, r.crowd(), d->meshes, *d->run->animation, d->tints,
                                                            r.crowd_desc());
    const Camera camera = d->run->camera(t);
    const SceneLook look;
    d->renderer->set_frame(r.slot(), camera, r.width(), r.height(), look);
    r.submit_frame(look, animated_crowd_passes(*d->renderer));
  };
  s.advance = [d](double t) { d->run->run_until(t); };
  s.owner = data;
  return s;
}

RenderScene make_scene_render(const std::string& scene_path, const std::string& model_path, int count) {
  struct Data {
    SynergyModel model;
    Scene scene;
    std::unique_ptr<SceneRunner> runner;
    std::unique_ptr<SceneCameraRig> rig;
  };
  auto data = std::make_shared<Data>();
  data->model = load_model_or_default(model_path);
  data->scene = load_scene_or_default(scene_path, data->model, count);
  for (size_t g = 0; g < data->scene.groups.size(); ++g)
    if (!data->scene.groups[g].character.empty())
      throw InputError(data->scene.source + ": groups[" + std::to_string(g) +
                       "].character: characters other than the procedural humanoid need --animation gpu");
  data->runner = std::make_unique<SceneRunner>(data->scene, data->model, /*measure=*/false);
  data->rig = std::make_unique<SceneCameraRig>(data->scene, data->runner->setup());
  RenderScene s;
  s.mesh = make_humanoid_mesh(data->model.skeleton);
  s.joint_count = data->model.skeleton.joint_count();
  s.count = data->scene.count();
  s.crowd_extent = formation_extent(data->runner->setup());
  s.description = "scene " + (data->scene.name.empty() ? data->scene.source : data->scene.name) + " (" +
                  readable_number(data->scene.duration) + " s, CPU animation)";
  Data* d = data.get();
  s.evaluate = [d](double t, std::span<gpu::SkinMatrix> out) {
    run_scene_until(*d->runner, *d->rig, t);
    const auto skins = d->runner->cpu_animation()->skin_matrices();
    std::copy(skins.begin(), skins.end(), out.begin());
    return centroid_of(d->runner->simulation());
  };
  s.write_instances = [d](std::span<gpu::InstanceData> out) {
    const CrowdSetup& setup = d->runner->setup();
    for (size_t i = 0; i < setup.tint_upper.size(); ++i) {
      out[i].tint_upper = setup.tint_upper[i];
      out[i].tint_lower = setup.tint_lower[i];
    }
  };
  // The rig frames the crowd itself when the scene has no camera (the same framing as camera()).
  s.camera_path = [d](double t) { return d->rig->at(t, d->runner->simulation().positions()); };
  s.owner = data;
  return s;
}

namespace {

// A recording's header against the model render --state draws it with: the model fingerprint,
// the sizes and the baked source maps; InputError naming `state_path` or `model_name`.
void check_state_model(const CrowdStateHeader& h, const SynergyModel& model, const std::string& model_path,
                       const std::string& model_name, const std::string& state_path) {
  if (h.model_fingerprint != model_fingerprint(model_path))
    throw InputError(state_path + ": was recorded with another model than " + model_name +
                     " (model fingerprints differ; pass the --model it was recorded with)");
  if (h.styles != model.styles.size() || h.sources != model.sources ||
      h.joints != uint32_t(model.skeleton.joint_count()))
    throw InputError(state_path + ": sizes (" + std::to_string(h.styles) + " styles, " + std::to_string(h.sources) +
                     " sources, " + std::to_string(h.joints) + " joints) do not match " + model_name);
  if (model.lut.resolution == 0) throw InputError(model_name + ": the model has no baked source maps (LUT)");
}

// The recorded frame's controls written into `out` (one per character, out.size() of them).
void recorded_controls(const CrowdStateFrame& frame, std::span<CharacterControl> out) {
  for (size_t c = 0; c < out.size(); ++c) {
    const glm::vec4 k = frame.controls[c];
    out[c] = CharacterControl{glm::vec2(k.x, k.y), k.z, k.w, frame.gait[c]};
    for (size_t f = 0; f < 2; ++f) {
      const float* p = frame.plants.data() + 8 * c + 4 * f;
      out[c].plant[f] = FootPlant{glm::vec2(p[0], p[1]), p[2], p[3]};
    }
  }
}

// The recorded frame's camera.
Camera recorded_camera(const CrowdStateFrame& frame) {
  Camera camera;
  camera.position = frame.camera_position;
  camera.target = frame.camera_target;
  camera.fov_y_degrees = frame.camera_fov_degrees;
  return camera;
}

}  // namespace

StateRender make_state_render(const vk::Context& ctx, const std::string& state_path, const std::string& model_path) {
  struct Data {
    SynergyModel model;
    std::unique_ptr<CrowdStateReader> reader;
    CrowdStateFrame frame;
    std::unique_ptr<GpuCrowdAnimation> animation;
    SceneBodies bodies;             // the recorded body types (meshes, textures) and sizes
    std::vector<CrowdMesh> meshes;  // per body type; textures point into bodies.textures
    std::vector<gpu::InstanceData> tints;
    std::unique_ptr<AnimatedCrowdRenderer> renderer;
    double fps = 30.0;
  };
  auto data = std::make_shared<Data>();
  // The model without load_model_or_default's body check: a recording made with another model is
  // reported as that first (its body is built, naming the file, below).
  data->model = model_path.empty() ? decode_model(default_model_bytes(), "embedded default model") : load_model(model_path);
  data->reader = std::make_unique<CrowdStateReader>(state_path);
  const CrowdStateHeader& h = data->reader->header();
  const SynergyModel& model = data->model;
  const std::string model_name = model_path.empty() ? std::string("the embedded default model") : model_path;
  check_state_model(h, model, model_path, model_name, state_path);
  data->fps = h.fps;
  for (const CrowdStateTint& t : data->reader->tints()) data->tints.push_back({t.upper, t.lower});

  StateRender out;
  RenderScene& s = out.scene;
  out.fps = h.fps;
  out.frames = h.frames;
  s.mesh = make_humanoid_mesh(model.skeleton, model_name);
  // The bodies as the scene run built them: its character files, checked by fingerprint.
  data->bodies = make_recorded_bodies(data->reader->bodies(), model, s.mesh, state_path);
  for (size_t t = 0; t < data->bodies.meshes.size(); ++t)
    data->meshes.push_back({build_mesh_lods(data->bodies.meshes[t]), &data->bodies.textures[t]});
  s.joint_count = model.skeleton.joint_count();
  s.count = int(h.characters);
  s.description = "recorded state " + state_path + " (" + std::to_string(h.frames) + " frames at " +
                  readable_number(h.fps) + " fps, GPU mix + FK, culling and LOD)";
  // The animation starts from frame 0's controls; every frame then overwrites its inputs.
  data->reader->read_frame(0, data->frame);
  std::vector<CharacterControl> controls(h.characters);
  recorded_controls(data->frame, controls);
  const std::vector<float> phase(h.characters, 0.0f);
  data->animation = std::make_unique<GpuCrowdAnimation>(ctx, data->model, data->bodies.bodies, controls,
                                                        data->frame.blends, phase);
  Data* d = data.get();
  s.submit = [&ctx, d](OffscreenRenderer& r, double t) {
    // t = f / fps exactly as the render loop computes it; the nearest frame index is f.
    const auto f = uint64_t(std::llround(t * d->fps));
    d->reader->read_frame(f, d->frame);
    GpuCrowdAnimation& a = *d->animation;
    recorded_controls(d->frame, a.controls());
    std::copy(d->frame.blends.begin(), d->frame.blends.end(), a.blends().begin());
    a.replay_step(d->frame.y, d->frame.ydot);  // mix + FK of the recorded state, as the recorded step posed it
    if (!d->renderer)
      d->renderer = std::make_unique<AnimatedCrowdRenderer>(ctx, r.crowd(), d->meshes, a, d->tints, r.crowd_desc());
    const SceneLook look;
    d->renderer->set_frame(r.slot(), recorded_camera(d->frame), r.width(), r.height(), look);
    r.submit_frame(look, animated_crowd_passes(*d->renderer));
  };
  s.advance = [](double) {};  // nothing to re-simulate: every frame is recorded
  out.check_frames = [d](int64_t first, int64_t end) {
    CrowdStateFrame scratch;
    for (int64_t f = first; f < end; ++f) d->reader->read_frame(uint64_t(f), scratch);
  };
  s.owner = data;
  return out;
}

}  // namespace crowdsynth
