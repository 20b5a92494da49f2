// Measurements of the runtime synthesis on a model file (issue 4); prints markdown tables to
// stdout. Not a test: the numbers go into docs/learner.md.
//   (a) per style: joint-angle RMS error (degrees) over one gait cycle of the synthesized cycle
//       against the style's mean training cycle, for the oscillator drive through the LUT (after
//       the oscillators settle) and the phase drive, and for the PCA-6 and anechoic-3
//       reconstructions of that mean cycle (learner code: pca.h, anechoic.h, the model fit's
//       options). The error of one joint at one sample is the angle between the rotations of its
//       rotation vectors (the 3 DOFs of the joint; dropped components at their fill), RMS over the
//       T samples and over every joint with at least one learned DOF (the pelvis in its heading
//       frame included); root height separately (cm).
//   (c) per style: the left foot's landing and ankle motion in each of those cycles, in the
//       anechoic fits with 4 and 6 sources, and in anechoic fits of 3 and 4 sources on the
//       style-balanced training set (each style's cycles repeated to about the count of the style
//       with most; the CMU styles have 2-6 cycles, the 100STYLE ones 57-67), with their joint-angle
//       RMS errors as in (a) (forward kinematics of the canonical skeleton): the
//       landing pitch, the foot's (ankle -> toe joint) largest toe-up pitch within [-1/8, +1/16]
//       of the cycle around the left heel strike (sample 0), taken from its flat-foot pitch (the
//       median over 10-40 % of the cycle, mid-stance), degrees, toe up > 0; and the ankle range,
//       max - min over the cycle of the angle between shank (knee -> ankle) and foot, degrees.
//   (b) CPU reference cost per character-step for 1,000 characters (one thread, wall time): the
//       oscillator substeps of a 30 fps frame, LUT mixing, pose + forward kinematics, skinning
//       matrices, and SynergyCrowd::evaluate (all of it) per frame.
// Usage: synthesis_study [mocap_dir] [--model FILE] [--config FILE] [--no-cost] (--no-cost: skip (b))
//   (defaults: $CROWDSYNTH_MOCAP_DIR or ../shared/mocap, assets/default_model.csm,
//    learning/configs/default.json)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "anim/forward_kinematics.h"
#include "anim/humanoid_mesh.h"
#include "anim/oscillator_drive.h"
#include "anim/skinning.h"
#include "anim/synergy_crowd.h"
#include "anim/synergy_mixing.h"
#include "base/input_error.h"
#include "data/joint_angles.h"
#include "data/mocap_dataset.h"
#include "demixing/anechoic.h"
#include "demixing/pca.h"
#include "io/model_file.h"
#include "pipeline/learn_config.h"

using namespace crowdsynth;
using namespace crowdsynth::learn;

namespace {

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// A cycle as full DOF vectors (kJointAngleDofCount x T, canonical DOF order).
using Cycle = Eigen::MatrixXd;

struct CycleError {
  double angle_deg = 0.0;  // RMS joint-angle error
  double height_cm = 0.0;  // RMS root-height error
};

// Joints (0..18) with at least one learned rotation DOF.
std::vector<int> learned_joints(const SynergyModel& m) {
  std::vector<int> out;
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    bool any = false;
    for (int a = 0; a < 3; ++a) any |= m.dofs[joint_dof(j) + a].learned;
    if (any) out.push_back(j);
  }
  return out;
}

// Error of `x` against `ref` with x's column (k + shift) mod T.
CycleError cycle_error(const Cycle& x, const Cycle& ref, const std::vector<int>& joints,
                       int shift = 0) {
  const int T = static_cast<int>(ref.cols());
  double sa = 0.0, sh = 0.0;
  for (int k = 0; k < T; ++k) {
    const int c = (k + shift) % T;
    for (int j : joints) {
      const int d = joint_dof(j);
      const glm::dquat a = rotation_exp({x(d, c), x(d + 1, c), x(d + 2, c)});
      const glm::dquat b = rotation_exp({ref(d, k), ref(d + 1, k), ref(d + 2, k)});
      const glm::dquat q = glm::inverse(a) * b;
      const double angle = 2.0 * std::atan2(glm::length(glm::dvec3(q.x, q.y, q.z)), std::abs(q.w));
      sa += angle * angle;
    }
    const double h = x(kRootHeightDof, c) - ref(kRootHeightDof, k);
    sh += h * h;
  }
  return {glm::degrees(std::sqrt(sa / (T * static_cast<double>(joints.size())))),
          100.0 * std::sqrt(sh / T)};
}

Cycle to_cycle(const std::vector<std::vector<float>>& frames) {
  Cycle c(static_cast<Eigen::Index>(frames[0].size()), static_cast<Eigen::Index>(frames.size()));
  for (size_t k = 0; k < frames.size(); ++k)
    for (size_t d = 0; d < frames[k].size(); ++d)
      c(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(k)) = frames[k][d];
  return c;
}

// Phase drive: the model's cycle at the T sample times.
Cycle phase_cycle(const SynergyModel& m, int style) {
  std::vector<float> blend(m.styles.size(), 0.0f), w(m.learned_count() * m.sources),
      mean(m.learned_count());
  blend[style] = 1.0f;
  blend_styles(m, blend, w, mean);
  std::vector<std::vector<float>> frames(m.samples, std::vector<float>(m.dofs.size()));
  std::vector<double> times(m.sources);
  for (uint32_t k = 0; k < m.samples; ++k) {
    std::fill(times.begin(), times.end(), static_cast<double>(k));
    mix_sources(m, w, mean, times, frames[k]);
  }
  return to_cycle(frames);
}

// Oscillator drive: settle for `settle_s`, then 4T samples over one cycle at the style's cadence.
// The oscillators integrate on a substep of (cycle / 8T) so every sample falls on a substep (the
// runtime's 1/120 s would quantize the sample times; RK4 at either step is exact to ~1e-7 rad per
// cycle, oscillator_network.h). Returns the cycle at the best of the 4T circular shifts (the free
// oscillator's phase origin is arbitrary) and that shift in samples of T.
struct OscillatorCycle {
  Cycle x;  // 4T columns
};
OscillatorCycle oscillator_cycle(SynergyModel m, int style, double settle_s) {
  const double duration = m.styles[style].cycle_duration;
  const int samples = 4 * static_cast<int>(m.samples);
  m.oscillator.dt = duration / (2.0 * samples);
  const std::vector<float> cadence = {1.0f / static_cast<float>(duration)}, phase = {0.0f};
  OscillatorDrive drive(m, cadence, phase);
  std::vector<float> blend(m.styles.size(), 0.0f), w(m.learned_count() * m.sources),
      mean(m.learned_count());
  blend[style] = 1.0f;
  blend_styles(m, blend, w, mean);
  drive.advance(std::ceil(settle_s / duration) * duration);
  std::vector<std::vector<float>> frames(samples, std::vector<float>(m.dofs.size()));
  for (int k = 0; k < samples; ++k) {
    drive.mix(0, w, mean, frames[k]);
    drive.advance(duration / samples);
  }
  return {to_cycle(frames)};
}

// Best alignment of a 4T-sample cycle to a T-sample reference: columns shift + 4k.
std::pair<CycleError, double> best_alignment(const Cycle& fine, const Cycle& ref,
                                             const std::vector<int>& joints) {
  const int T = static_cast<int>(ref.cols());
  CycleError best{1e30, 0.0};
  double best_shift = 0.0;
  for (int s = 0; s < 4 * T; ++s) {
    Cycle x(fine.rows(), T);
    for (int k = 0; k < T; ++k) x.col(k) = fine.col((s + 4 * k) % (4 * T));
    const CycleError e = cycle_error(x, ref, joints);
    if (e.angle_deg < best.angle_deg) {
      best = e;
      best_shift = s / 4.0;
    }
  }
  return {best, best_shift};
}

// (c): landing pitch and ankle range of the left foot in a cycle (columns = samples).
struct FootMotion {
  double landing_deg = 0.0, ankle_range_deg = 0.0;
};
FootMotion foot_motion(const SynergyModel& m, const Cycle& x) {
  const Skeleton& sk = m.skeleton;
  const int knee = sk.find("ltibia"), ankle = sk.find("lfoot"), toe = sk.find("ltoes");
  const int T = static_cast<int>(x.cols());
  std::vector<float> dofs(static_cast<size_t>(x.rows()));
  std::vector<glm::quat> rotations(static_cast<size_t>(sk.joint_count()));
  std::vector<glm::vec3> translations = sk.offsets;
  std::vector<glm::mat4> world(static_cast<size_t>(sk.joint_count()));
  std::vector<double> pitch(T), bend(T);
  for (int k = 0; k < T; ++k) {
    for (Eigen::Index d = 0; d < x.rows(); ++d) dofs[static_cast<size_t>(d)] = static_cast<float>(x(d, k));
    translations[0] = glm::vec3(0.0f, pose_from_dofs(m, dofs, 0.0f, rotations), 0.0f);
    forward_kinematics(sk, rotations, translations, glm::mat4(1.0f), world);
    const glm::dvec3 a(world[ankle][3]), kn(world[knee][3]), t(world[toe][3]);
    const glm::dvec3 foot = t - a, shank = a - kn;
    pitch[k] = glm::degrees(std::atan2(foot.y, glm::length(glm::dvec2(foot.x, foot.z))));
    bend[k] = glm::degrees(std::acos(std::clamp(glm::dot(glm::normalize(foot), glm::normalize(shank)), -1.0, 1.0)));
  }
  std::vector<double> stance(pitch.begin() + T / 10, pitch.begin() + (4 * T) / 10);
  std::nth_element(stance.begin(), stance.begin() + long(stance.size() / 2), stance.end());
  const double flat = stance[stance.size() / 2];
  double landing = -1e30;
  for (int k = -T / 8; k <= T / 16; ++k) landing = std::max(landing, pitch[(k + T) % T] - flat);
  const auto [lo, hi] = std::minmax_element(bend.begin(), bend.end());
  return {landing, *hi - *lo};
}

// (b): ns per character for each stage, 1,000 characters, `frames` frames at 30 fps.
void cpu_cost(const SynergyModel& m) {
  constexpr int kCharacters = 1000, kFrames = 300;
  constexpr double kFrame = 1.0 / 30.0;
  const std::vector<int> styles = [&] {
    std::vector<int> s;
    for (size_t i = 0; i < m.styles.size(); ++i) s.push_back(static_cast<int>(i));
    return s;
  }();
  const std::vector<SynergyWalker> walkers = synergy_grid(m, kCharacters, styles, 1);
  std::vector<float> cadence, phase;
  std::vector<std::vector<float>> weights, means;
  for (const SynergyWalker& w : walkers) {
    const int s =
        static_cast<int>(std::max_element(w.blend.begin(), w.blend.end()) - w.blend.begin());
    cadence.push_back(1.0f / m.styles[s].cycle_duration);
    phase.push_back(w.phase);
    weights.emplace_back(m.learned_count() * m.sources);
    means.emplace_back(m.learned_count());
    blend_styles(m, w.blend, weights.back(), means.back());
  }
  OscillatorDrive drive(m, cadence, phase);
  const SkinnedMesh mesh = make_humanoid_mesh(m.skeleton);
  const int joints = m.skeleton.joint_count();
  std::vector<float> dofs(static_cast<size_t>(kCharacters) * m.dofs.size());
  std::vector<glm::quat> rotations(static_cast<size_t>(kCharacters) * joints);
  std::vector<glm::mat4> world(static_cast<size_t>(kCharacters) * joints);
  std::vector<gpu::SkinMatrix> skin(static_cast<size_t>(kCharacters) * joints);
  std::vector<glm::vec3> translations = m.skeleton.offsets;
  const int substeps = static_cast<int>(std::lround(kFrame / m.oscillator.dt));
  double t_osc = 0.0, t_mix = 0.0, t_fk = 0.0, t_skin = 0.0;
  double checksum = 0.0;
  for (int f = 0; f < kFrames; ++f) {
    double t0 = now_s();
    drive.advance(kFrame);
    double t1 = now_s();
    t_osc += t1 - t0;
    const size_t nd = m.dofs.size();
    for (int c = 0; c < kCharacters; ++c)
      drive.mix(c, weights[c], means[c], std::span<float>(dofs).subspan(c * nd, nd));
    double t2 = now_s();
    t_mix += t2 - t1;
    for (int c = 0; c < kCharacters; ++c) {
      const auto r =
          std::span<glm::quat>(rotations).subspan(static_cast<size_t>(c) * joints, joints);
      translations[0].y =
          pose_from_dofs(m, std::span<const float>(dofs).subspan(c * nd, nd), 0.0f, r);
      forward_kinematics(
          m.skeleton, r, translations, glm::mat4(1.0f),
          std::span<glm::mat4>(world).subspan(static_cast<size_t>(c) * joints, joints));
    }
    double t3 = now_s();
    t_fk += t3 - t2;
    for (int c = 0; c < kCharacters; ++c)
      for (int j = 0; j < joints; ++j) {
        const size_t i = static_cast<size_t>(c) * joints + j;
        skin[i] = to_skin_matrix(world[i] * mesh.inverse_bind[j]);
      }
    t_skin += now_s() - t3;
    checksum += skin[static_cast<size_t>(f % kCharacters) * joints + 3].rows[0].w;
  }
  // The whole per-frame path as the crowd runs it.
  SynergyCrowd crowd(m, mesh, walkers, SynergyCrowd::Drive::Oscillators);
  double t_all = 0.0;
  for (int f = 1; f <= kFrames; ++f) {
    const double t0 = now_s();
    crowd.evaluate(f * kFrame, skin);
    t_all += now_s() - t0;
  }
  const double per = 1e9 / (static_cast<double>(kFrames) * kCharacters);
  std::printf(
      "## (b) CPU reference cost per character-step\n\n%d characters, %d frames at 30 fps (%d "
      "oscillator "
      "substeps of %.4g s per frame), %d joints, %zu learned DOFs x %u sources, one thread, wall "
      "time (checksum %.3g)\n\n",
      kCharacters, kFrames, substeps, m.oscillator.dt, joints, m.learned_count(), m.sources,
      checksum);
  std::printf("| stage | ns per character per frame |\n|---|---:|\n");
  std::printf("| oscillator substeps (%d x RK4) | %.0f |\n", substeps, t_osc * per);
  std::printf("| of which one substep | %.0f |\n", t_osc * per / substeps);
  std::printf("| LUT mixing (OscillatorDrive::mix) | %.0f |\n", t_mix * per);
  std::printf("| pose_from_dofs + forward kinematics | %.0f |\n", t_fk * per);
  std::printf("| skinning matrices (world x inverse bind -> 3x4) | %.0f |\n", t_skin * per);
  std::printf("| sum of the stages | %.0f |\n", (t_osc + t_mix + t_fk + t_skin) * per);
  std::printf("| SynergyCrowd::evaluate (all of it) | %.0f |\n\n", t_all * per);
  std::printf("1,000 characters per frame: %.2f ms (SynergyCrowd::evaluate).\n",
              t_all / kFrames * 1e3);
}

}  // namespace

int main(int argc, char** argv) {
  std::string model_path = "assets/default_model.csm",
              config_path = "learning/configs/default.json", mocap;
  bool no_cost = false;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--model") && a + 1 < argc) {
      model_path = argv[++a];
    } else if (!std::strcmp(argv[a], "--no-cost")) {
      no_cost = true;
    } else if (!std::strcmp(argv[a], "--config") && a + 1 < argc) {
      config_path = argv[++a];
    } else {
      mocap = argv[a];
    }
  }
  if (mocap.empty()) {
    const char* env = std::getenv("CROWDSYNTH_MOCAP_DIR");
    mocap = env && *env ? env : "../shared/mocap";
  }
  try {
    const SynergyModel model = load_model(model_path);
    const LearnConfig config = load_learn_config(config_path, mocap);
    MocapDatasetOptions dopt;
    dopt.cycles.samples = config.samples_per_cycle;
    const double t0 = now_s();
    const MocapDataset data = build_training_dataset(config, dopt);
    // The model's learned DOFs must be the data set's kept ones (same config, same learner).
    bool same = model.samples == static_cast<uint32_t>(config.samples_per_cycle) &&
                model.dofs.size() == static_cast<size_t>(kJointAngleDofCount) &&
                model.styles.size() == data.report.styles.size();
    for (size_t r = 0; same && r < data.report.kept_dofs.size(); ++r)
      same = model.dofs[data.report.kept_dofs[r]].learned;
    same = same && model.learned_count() == data.report.kept_dofs.size();
    if (!same) {
      std::fprintf(stderr,
                   "synthesis_study: %s was not learned from %s (DOFs, styles or T differ)\n",
                   model_path.c_str(), config_path.c_str());
      return 1;
    }
    AnechoicOptions aopt;
    aopt.sources = 3;
    const AnechoicFit anechoic = fit_anechoic(data.trials, aopt);
    const MixtureModel pca = fit_pca(data.trials, 6);
    const std::vector<int> joints = learned_joints(model);
    std::printf(
        "# Synthesis study: %s\n\nmodel %s (%zu styles, %u sources, %zu learned DOFs, T = %u); "
        "training data "
        "%s: %zu cycles (%.1f s, fits included)\n\n",
        model_path.c_str(), model_path.c_str(), model.styles.size(), model.sources,
        model.learned_count(), model.samples, config_path.c_str(), data.trials.size(),
        now_s() - t0);
    std::printf(
        "## (a) Synthesized cycle vs the style's mean training cycle\n\n"
        "Joint-angle RMS error in degrees over one cycle and the %zu joints with learned DOFs "
        "(angle between "
        "the rotations of the joint's rotation vectors); root height RMS in cm in brackets. "
        "Oscillator drive: "
        "after 10 s of settling, at the best of 4T circular shifts (shift in samples of T). "
        "Anechoic-3 and "
        "PCA-6: the learner's fits of all styles' training cycles (anechoic training VAF %.4f), "
        "reconstructed "
        "for the style.\n\n",
        joints.size(), anechoic.training_vaf);
    std::printf(
        "| style | cycles | oscillators + LUT | shift | phase drive | anechoic-3 | PCA-6 |\n"
        "|---|---:|---:|---:|---:|---:|---:|\n");
    std::vector<std::vector<FootMotion>> feet(model.styles.size());
    // Anechoic fits with 4 and 6 sources, then 3 and 4 on the style-balanced set.
    std::vector<int> count(model.styles.size(), 0);
    int most = 0;
    for (const Trial& t : data.trials) most = std::max(most, ++count[static_cast<size_t>(t.group)]);
    TrialSet balanced;
    for (const Trial& t : data.trials)
      for (long r = std::max(1L, std::lround(double(most) / count[static_cast<size_t>(t.group)])); r > 0; --r)
        balanced.push_back(t);
    const char* variant[] = {"anechoic-4", "anechoic-6", "balanced anechoic-3", "balanced anechoic-4"};
    std::vector<AnechoicFit> more;
    for (int v = 0; v < 4; ++v) {
      AnechoicOptions o = aopt;
      o.sources = v == 0 || v == 3 ? 4 : v == 1 ? 6 : 3;
      more.push_back(fit_anechoic(v < 2 ? data.trials : balanced, o));
    }
    std::vector<std::vector<double>> more_error(model.styles.size());
    for (size_t s = 0; s < model.styles.size(); ++s) {
      const int g = static_cast<int>(s);
      Eigen::MatrixXd mean_kept =
          Eigen::MatrixXd::Zero(data.trials[0].x.rows(), data.trials[0].x.cols());
      int count = 0;
      for (const Trial& t : data.trials)
        if (t.group == g) mean_kept += t.x, ++count;
      mean_kept /= count;
      const Cycle ref = expand_dofs(mean_kept, data.report);
      const Cycle fine = oscillator_cycle(model, g, 10.0).x;
      const auto [osc, shift] = best_alignment(fine, ref, joints);
      Cycle aligned(fine.rows(), ref.cols());
      const int T = static_cast<int>(ref.cols()), s4 = static_cast<int>(std::lround(4.0 * shift));
      for (int k = 0; k < T; ++k) aligned.col(k) = fine.col((s4 + 4 * k) % (4 * T));
      feet[s] = {foot_motion(model, ref), foot_motion(model, aligned), foot_motion(model, phase_cycle(model, g)),
                 foot_motion(model, expand_dofs(reconstruct(anechoic.model, g), data.report)),
                 foot_motion(model, expand_dofs(reconstruct(pca, g), data.report))};
      for (const AnechoicFit& f : more) {
        const Cycle x = expand_dofs(reconstruct(f.model, g), data.report);
        feet[s].push_back(foot_motion(model, x));
        more_error[s].push_back(cycle_error(x, ref, joints).angle_deg);
      }
      const CycleError ph = cycle_error(phase_cycle(model, g), ref, joints);
      const CycleError an =
          cycle_error(expand_dofs(reconstruct(anechoic.model, g), data.report), ref, joints);
      const CycleError pc = cycle_error(expand_dofs(reconstruct(pca, g), data.report), ref, joints);
      std::printf("| %s | %d | %.2f (%.2f) | %.2f | %.2f (%.2f) | %.2f (%.2f) | %.2f (%.2f) |\n",
                  model.styles[s].name.c_str(), count, osc.angle_deg, osc.height_cm, shift,
                  ph.angle_deg, ph.height_cm, an.angle_deg, an.height_cm, pc.angle_deg,
                  pc.height_cm);
    }
    std::printf(
        "\n## (c) Left foot: landing pitch and ankle range\n\n"
        "Landing: largest toe-up foot pitch (ankle -> toe joint) within [-1/8, +1/16] of the cycle "
        "around the left heel strike, from the mid-stance (10-40 %%) median pitch; ankle: range of "
        "the shank-foot angle over the cycle; degrees, landing / ankle range. Balanced: each "
        "style's cycles repeated %d / (its cycles) times, rounded.\n\n"
        "| style | mean cycle | oscillators + LUT | phase drive | anechoic-3 | PCA-6 |",
        most);
    for (const char* v : variant) std::printf(" %s |", v);
    std::printf("\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (size_t s = 0; s < model.styles.size(); ++s) {
      std::printf("| %s |", model.styles[s].name.c_str());
      for (const FootMotion& f : feet[s]) std::printf(" %+.1f / %.1f |", f.landing_deg, f.ankle_range_deg);
      std::printf("\n");
    }
    std::printf("\nJoint-angle RMS error (degrees, as in (a)) of those fits:\n\n| style |");
    for (const char* v : variant) std::printf(" %s |", v);
    std::printf("\n|---|---:|---:|---:|---:|\n");
    for (size_t s = 0; s < model.styles.size(); ++s) {
      std::printf("| %s |", model.styles[s].name.c_str());
      for (double e : more_error[s]) std::printf(" %.2f |", e);
      std::printf("\n");
    }
    std::printf("\npooled training VAF:");
    for (size_t v = 0; v < more.size(); ++v) std::printf(" %s %.4f%s", variant[v], more[v].training_vaf, v + 1 < more.size() ? "," : "\n\n");
    if (!no_cost) cpu_cost(model);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "synthesis_study: %s\n", e.what());
    return 1;
  }
  return 0;
}
