#include "anim/skeleton.h"

#include <stdexcept>

namespace crowdsynth {

int Skeleton::find(std::string_view name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

void Skeleton::validate() const {
  const size_t n = names.size();
  if (parents.size() != n || offsets.size() != n || is_end_site.size() != n)
    throw std::invalid_argument("skeleton: names, parents, offsets and is_end_site differ in length");
  if (n == 0) throw std::invalid_argument("skeleton: no joints");
  for (size_t i = 0; i < n; ++i) {
    if (parents[i] >= static_cast<int32_t>(i) || parents[i] < -1)
      throw std::invalid_argument("skeleton: joint '" + names[i] + "' has parent index " +
                                  std::to_string(parents[i]) + " (must be -1 or < own index)");
    if (i > 0 && parents[i] < 0)
      throw std::invalid_argument("skeleton: joint '" + names[i] + "' is a second root");
    if (is_end_site[i] > 1)
      throw std::invalid_argument("skeleton: joint '" + names[i] + "' has end-site flag " +
                                  std::to_string(int(is_end_site[i])) + " (must be 0 or 1)");
    // An End Site is a leaf (it has no channels; FK and the BVH writer rely on it).
    if (parents[i] >= 0 && is_end_site[size_t(parents[i])])
      throw std::invalid_argument("skeleton: joint '" + names[size_t(parents[i])] +
                                  "' is an End Site but has children ('" + names[i] + "')");
  }
}

}  // namespace crowdsynth
