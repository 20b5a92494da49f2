#pragma once
// Numbers in messages and reports, for people: the shortest of fixed or exponent notation with up
// to six significant digits ("3.5", "0.99", "1e-05"), never "3.500000".
#include <string>

namespace crowdsynth {

std::string readable_number(double v);

}  // namespace crowdsynth
