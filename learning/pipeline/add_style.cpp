#include "pipeline/add_style.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "base/input_error.h"
#include "data/joint_map_detect.h"
#include "data/mocap_dataset.h"
#include "io/bvh.h"
#include "io/model_file.h"
#include "pipeline/learn_config.h"
#include "pipeline/learner_version.h"
#include "primitives/model_builder.h"
#include "primitives/stance_floor.h"

namespace crowdsynth::learn {
namespace {

std::string flag(const AddStyleRun& run) {
  return "--add-style " + run.name;
}

// Throws unless the model's DOFs are the learner's layout (canonical_dof_channels), so that the
// clip's DOF vector lines up with the model's learned DOFs.
void check_layout(const SynergyModel& model, const std::string& model_name) {
  MocapDatasetReport all;  // every DOF kept: the layout without the learned flags
  for (int d = 0; d < kJointAngleDofCount; ++d) all.kept_dofs.push_back(d);
  const std::vector<DofChannel> want = canonical_dof_channels(all);
  bool same = model.dofs.size() == want.size();
  for (size_t d = 0; same && d < want.size(); ++d)
    same = model.dofs[d].kind == want[d].kind && model.dofs[d].joint == want[d].joint &&
           model.dofs[d].axis == want[d].axis;
  if (!same || model.skeleton.joint_count() != canonical_skeleton().joint_count())
    throw InputError(model_name + ": its DOF layout is not the learner's canonical one (" +
                     std::to_string(model.dofs.size()) +
                     " DOFs), so a style cannot be added to it");
}

JointMap choose_map(const AddStyleRun& run, const BvhClip& clip, bool& detected) {
  detected = run.joint_map.empty();
  if (detected) return detect_joint_map(clip, run.joint_maps);
  const bool is_path = run.joint_map.find('/') != std::string::npos ||
                       std::filesystem::path(run.joint_map).extension() == ".json";
  const std::filesystem::path file =
      is_path ? std::filesystem::path(run.joint_map) : run.joint_maps / (run.joint_map + ".json");
  std::error_code ec;
  if (!std::filesystem::exists(file, ec))
    throw InputError("--joint-map: joint map " + file.string() + " does not exist");
  try {
    return load_joint_map(file);
  } catch (const InputError& e) {
    throw InputError(std::string("--joint-map: ") + e.what());
  }
}

// The model phase (in [0, 1)) of a clip phase: the cycle's sample t is model time t + shift.
float model_phase(double clip_phase, double shift, int samples) {
  const double p = clip_phase + shift / samples;
  return static_cast<float>(p - std::floor(p));
}

}  // namespace

AddedStyle add_style(SynergyModel& model, const AddStyleRun& run) {
  if (!valid_style_name(run.name))
    throw InputError("--add-style: style name '" + run.name +
                     "' may only contain letters, digits, '_', '-' and '.' (1 to 64 characters)");
  if (model.find_style(run.name) >= 0) {
    std::string names;
    for (const SynergyStyle& s : model.styles) names += (names.empty() ? "" : ", ") + s.name;
    throw InputError(flag(run) + ": " + run.model_name + " already has a style '" + run.name +
                     "' (its styles: " + names + ")");
  }
  check_layout(model, run.model_name);
  const BvhClip clip = load_bvh(run.bvh);
  AddedStyle out;
  const JointMap map = choose_map(run, clip, out.map_detected);
  out.map = map.name;

  MocapDatasetOptions options;
  options.cycles.samples = static_cast<int>(model.samples);
  MocapDataset data;
  try {
    data = build_mocap_dataset({{run.bvh, map, run.name}}, options);
  } catch (const StyleWithoutCycles& e) {
    throw InputError(flag(run) + ": no usable gait cycle in " + e.detail());
  }
  const ClipReport& clip_report = data.report.clips.front();
  const StyleReport& style_report = data.report.styles.front();
  out.cycles = clip_report.cycles_accepted;
  out.rejected = clip_report.cycles_found - clip_report.cycles_accepted;

  // The mean accepted cycle, on the model's learned DOFs (their order is the DOF order).
  const int T = static_cast<int>(model.samples);
  Eigen::MatrixXd full = Eigen::MatrixXd::Zero(kJointAngleDofCount, T);
  double left_off = 0, right_on = 0, right_off = 0;
  int n_left_off = 0, n_right_on = 0, n_right_off = 0;
  for (const GaitCycle& c : clip_report.cycles) {
    if (!c.accepted) continue;
    full += c.x;
    if (c.left_off_phase >= 0) left_off += c.left_off_phase, ++n_left_off;
    if (c.right_on_phase >= 0) right_on += c.right_on_phase, ++n_right_on;
    if (c.right_off_phase >= 0) right_off += c.right_off_phase, ++n_right_off;
  }
  full /= out.cycles;
  Eigen::MatrixXd cycle(static_cast<Eigen::Index>(model.learned_count()), T);
  for (size_t d = 0, r = 0; d < model.dofs.size(); ++d)
    if (model.dofs[d].learned)
      cycle.row(static_cast<Eigen::Index>(r++)) = full.row(static_cast<Eigen::Index>(d));
  out.fit = fit_style_to_model(model, cycle);

  // As model_builder.cpp: the measured cadence, speed, curvature and contact phases (the same
  // fallbacks where a cycle has no such event), moved onto the model's phase by the shift.
  SynergyStyle s;
  s.name = run.name;
  s.cycle_duration = static_cast<float>(style_report.mean_duration_s);
  s.speed = static_cast<float>(style_report.mean_speed_mps);
  s.curvature = static_cast<float>(style_report.mean_curvature_deg);
  s.left_contact_begin = model_phase(0.0, out.fit.shift, T);
  s.left_contact_end = model_phase(n_left_off ? left_off / n_left_off : 0.6, out.fit.shift, T);
  s.right_contact_begin = model_phase(n_right_on ? right_on / n_right_on : 0.5, out.fit.shift, T);
  s.right_contact_end = model_phase(n_right_off ? right_off / n_right_off : 0.1, out.fit.shift, T);
  for (Eigen::Index i = 0; i < cycle.rows(); ++i) {
    s.means.push_back(static_cast<float>(out.fit.means[i]));
    for (uint32_t j = 0; j < model.sources; ++j)
      s.weights.push_back(static_cast<float>(out.fit.weights(i, j)));
  }
  // Levelled alone, so the model's own styles keep their values bit for bit.
  SynergyModel alone = model;
  alone.styles = {s};
  out.floor_shift_m = level_stance_floor(alone, kCanonicalStanceAnkleHeight).front();
  s.means = alone.styles.front().means;

  nlohmann::json prov = nlohmann::json::parse(model.provenance_json, nullptr, false);
  if (!prov.is_object()) prov = nlohmann::json::object();
  nlohmann::json added;
  added["name"] = run.name;
  added["clip"] = run.bvh.string();
  added["map"] = map.name;
  added["cycles"] = out.cycles;
  added["vaf_mean_cycle"] = out.fit.vaf;
  added["shift_samples"] = out.fit.shift;
  added["learner_version"] = learner_version();
  prov["added_styles"].push_back(added);

  SynergyModel next = model;
  next.styles.push_back(std::move(s));
  next.provenance_json = prov.dump(1);
  next.validate(run.model_name + " with style '" + run.name + "'");
  model = std::move(next);
  return out;
}

void run_add_style(const SynergyModel& base, const AddStyleRun& run,
                   const std::filesystem::path& out) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  SynergyModel model = base;
  std::fprintf(stderr, "learn: adding style '%s' from %s to %s\n", run.name.c_str(),
               run.bvh.c_str(), run.model_name.c_str());
  const AddedStyle a = add_style(model, run);
  const SynergyStyle& s = model.styles.back();
  std::fprintf(stderr,
               "learn: joint map %s (%s); %d cycles accepted, %d rejected, %.2f s/cycle, %.2f m/s, "
               "%+.1f deg/cycle\n",
               a.map.c_str(), a.map_detected ? "detected from the joint names" : "--joint-map",
               a.cycles, a.rejected, s.cycle_duration, s.speed, s.curvature);
  std::fprintf(
      stderr,
      "learn: weights fitted to the model's %u frozen sources: mean-cycle VAF %.6f, phase shift "
      "%.2f of %u samples; stance floor %+.1f cm (%.1f s)\n",
      model.sources, a.fit.vaf, a.fit.shift, model.samples, a.floor_shift_m * 100.0, elapsed());
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  save_model(out, model);
  std::printf("wrote %s (%ju bytes, %zu styles, added '%s': %d cycles, VAF %.4f) in %.1f s\n",
              out.c_str(), static_cast<uintmax_t>(std::filesystem::file_size(out)),
              model.styles.size(), run.name.c_str(), a.cycles, a.fit.vaf, elapsed());
}

}  // namespace crowdsynth::learn
