#include "pipeline/learner_version.h"

namespace crowdsynth::learn {
const char* learner_version() { return kLearnerVersion; }
}  // namespace crowdsynth::learn
