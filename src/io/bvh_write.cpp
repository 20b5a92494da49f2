#include "io/bvh_write.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <glm/gtx/euler_angles.hpp>

#include "io/atomic_file.h"

namespace crowdsynth {
namespace {

constexpr double kCentimetresPerMetre = 100.0;

void check_name(const std::string& name, int joint) {
  const bool blank_edge =
      !name.empty() && (std::isspace(static_cast<unsigned char>(name.front())) ||
                        std::isspace(static_cast<unsigned char>(name.back())));
  if (name.empty() || blank_edge || name.find_first_of("\r\n") != std::string::npos)
    throw std::invalid_argument("format_bvh: joint " + std::to_string(joint) +
                                " has an unusable name '" + name + "'");
}

void check_finite(double v, const char* what) {
  if (!std::isfinite(v))
    throw std::invalid_argument(std::string("format_bvh: ") + what + " is not finite");
}

// Depth-first order from the root, children in index order.
std::vector<int> depth_first(const Skeleton& s) {
  const int n = s.joint_count();
  std::vector<std::vector<int>> children(n);
  for (int i = 1; i < n; ++i) children[s.parents[i]].push_back(i);
  std::vector<int> order, stack = {0};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    order.push_back(j);
    for (auto it = children[j].rbegin(); it != children[j].rend(); ++it) stack.push_back(*it);
  }
  return order;
}

}  // namespace

std::string format_bvh(const Skeleton& skeleton, const BvhMotion& motion) {
  skeleton.validate();
  const int n = skeleton.joint_count();
  if (n < 1) throw std::invalid_argument("format_bvh: empty skeleton");
  if (skeleton.is_end_site[0]) throw std::invalid_argument("format_bvh: the root is an End Site");
  for (int i = 1; i < n; ++i) {
    if (skeleton.parents[i] < 0) throw std::invalid_argument("format_bvh: more than one root");
    if (skeleton.is_end_site[skeleton.parents[i]])
      throw std::invalid_argument("format_bvh: End Site '" + skeleton.names[skeleton.parents[i]] +
                                  "' has children");
  }
  for (int i = 0; i < n; ++i) check_name(skeleton.names[i], i);
  if (motion.frame_count < 1) throw std::invalid_argument("format_bvh: frame_count must be >= 1");
  if (!(motion.frame_time > 0.0) || !std::isfinite(motion.frame_time))
    throw std::invalid_argument("format_bvh: frame_time must be positive and finite");
  if (motion.local_rotations.size() != static_cast<size_t>(motion.frame_count) * n ||
      motion.root_positions.size() != static_cast<size_t>(motion.frame_count))
    throw std::invalid_argument("format_bvh: expected " + std::to_string(motion.frame_count) +
                                " x " + std::to_string(n) + " rotations and " +
                                std::to_string(motion.frame_count) + " root positions");

  const std::vector<int> order = depth_first(skeleton);
  std::string out = "HIERARCHY\n";
  char buf[160];
  std::vector<int> open;  // joints whose block is open
  for (int j : order) {
    while (!open.empty() && open.back() != skeleton.parents[j]) {
      open.pop_back();
      out += std::string(2 * open.size(), ' ') + "}\n";
    }
    const std::string pad(2 * open.size(), ' ');
    if (skeleton.is_end_site[j]) {
      out += pad + "End Site\n";
    } else {
      out += pad + (j == 0 ? "ROOT " : "JOINT ") + skeleton.names[j] + "\n";
    }
    out += pad + "{\n";
    const glm::dvec3 o = glm::dvec3(skeleton.offsets[j]) * kCentimetresPerMetre;
    check_finite(o.x + o.y + o.z, "an offset");
    std::snprintf(buf, sizeof buf, "%s  OFFSET %.6f %.6f %.6f\n", pad.c_str(), o.x, o.y, o.z);
    out += buf;
    if (!skeleton.is_end_site[j])
      out += pad +
             (j == 0 ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                     : "  CHANNELS 3 Zrotation Xrotation Yrotation\n");
    open.push_back(j);
  }
  while (!open.empty()) {
    open.pop_back();
    out += std::string(2 * open.size(), ' ') + "}\n";
  }
  std::snprintf(buf, sizeof buf, "MOTION\nFrames: %d\nFrame Time: %.9f\n", motion.frame_count,
                motion.frame_time);
  out += buf;
  for (int f = 0; f < motion.frame_count; ++f) {
    const glm::dvec3 p = glm::dvec3(motion.root_positions[f]) * kCentimetresPerMetre;
    check_finite(p.x + p.y + p.z, "a root position");
    std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f", p.x, p.y, p.z);
    out += buf;
    for (int j : order) {
      if (skeleton.is_end_site[j]) continue;
      const glm::dquat q =
          glm::normalize(glm::dquat(motion.local_rotations[static_cast<size_t>(f) * n + j]));
      check_finite(q.w + q.x + q.y + q.z, "a rotation");
      double z = 0.0, x = 0.0, y = 0.0;
      glm::extractEulerAngleZXY(glm::mat4_cast(q), z, x, y);  // R = Rz(z) Rx(x) Ry(y)
      std::snprintf(buf, sizeof buf, " %.6f %.6f %.6f", glm::degrees(z), glm::degrees(x),
                    glm::degrees(y));
      out += buf;
    }
    out += "\n";
  }
  return out;
}

void write_bvh(const std::filesystem::path& path, const Skeleton& skeleton,
               const BvhMotion& motion) {
  const std::string text = format_bvh(skeleton, motion);
  write_file_atomic(path, {reinterpret_cast<const uint8_t*>(text.data()), text.size()});
}

}  // namespace crowdsynth
