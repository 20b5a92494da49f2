#include "io/readable_number.h"

#include <cstdio>

namespace crowdsynth {

std::string readable_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace crowdsynth
