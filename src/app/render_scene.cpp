#include "app/render_scene.h"

#include <cmath>
#include <sstream>

#include "anim/clip_playback.h"
#include "anim/humanoid_mesh.h"
#include "anim/playback_crowd.h"
#include "anim/synergy_crowd.h"
#include "base/input_error.h"
#include "io/bvh.h"
#include "io/bvh_playback.h"
#include "io/model_file.h"

namespace crowdsynth {

Camera RenderScene::camera(const glm::vec3& centroid) const {
  return crowd_overview_camera(centroid, crowd_extent);
}

RenderScene make_bvh_scene(const std::filesystem::path& bvh, int count, uint64_t seed) {
  struct Data {
    ClipPoses clip;
    std::unique_ptr<PlaybackCrowd> crowd;
  };
  auto data = std::make_shared<Data>();
  data->clip = clip_poses_from_bvh(load_bvh(bvh));
  RenderScene s;
  s.mesh = make_humanoid_mesh(data->clip.skeleton, bvh.string());
  PlaybackCrowdDesc desc;
  desc.count = count;
  desc.seed = seed;
  data->crowd = std::make_unique<PlaybackCrowd>(data->clip, s.mesh, desc);
  s.joint_count = data->clip.skeleton.joint_count();
  s.count = count;
  s.crowd_extent = std::sqrt(float(count)) * 0.5f * (desc.spacing_across + desc.spacing_along);
  s.description = "BVH playback of " + bvh.filename().string();
  PlaybackCrowd* crowd = data->crowd.get();
  s.evaluate = [crowd](double t, std::span<gpu::SkinMatrix> out) { return crowd->evaluate(t, out); };
  s.write_instances = [crowd](std::span<gpu::InstanceData> out) { crowd->write_instances(out); };
  s.owner = data;
  return s;
}

RenderScene make_model_scene(const std::filesystem::path& model_path, int count, uint64_t seed,
                             const std::string& style_list) {
  struct Data {
    SynergyModel model;
    std::unique_ptr<SynergyCrowd> crowd;
  };
  auto data = std::make_shared<Data>();
  data->model = model_path.empty() ? decode_model(default_model_bytes(), "embedded default model")
                                   : load_model(model_path);
  const SynergyModel& m = data->model;
  std::vector<int> styles;
  std::stringstream list(style_list);
  for (std::string name; std::getline(list, name, ',');) {
    if (name.empty()) continue;
    const int s = m.find_style(name);
    if (s < 0) {
      std::string known;
      for (const auto& st : m.styles) known += (known.empty() ? "" : ", ") + st.name;
      throw InputError("unknown style '" + name + "' (the model has: " + known + ")");
    }
    styles.push_back(s);
  }
  if (styles.empty())
    for (size_t s = 0; s < m.styles.size(); ++s) styles.push_back(static_cast<int>(s));
  RenderScene s;
  s.mesh = make_humanoid_mesh(m.skeleton, model_path.empty() ? "embedded default model" : model_path.string());
  const auto drive = m.lut.resolution > 0 ? SynergyCrowd::Drive::Oscillators : SynergyCrowd::Drive::Phase;
  data->crowd = std::make_unique<SynergyCrowd>(m, s.mesh, synergy_grid(m, count, styles, seed), drive);
  s.joint_count = m.skeleton.joint_count();
  s.count = count;
  s.crowd_extent = std::sqrt(float(count)) * 1.8f;
  s.description = "synergy model (" + std::to_string(m.styles.size()) + " styles, " + std::to_string(m.sources) +
                  " sources, " + (drive == SynergyCrowd::Drive::Oscillators ? "oscillator drive" : "phase drive") + ")";
  SynergyCrowd* crowd = data->crowd.get();
  s.evaluate = [crowd](double t, std::span<gpu::SkinMatrix> out) { return crowd->evaluate(t, out); };
  s.write_instances = [crowd](std::span<gpu::InstanceData> out) { crowd->write_instances(out); };
  s.owner = data;
  return s;
}

}  // namespace crowdsynth
