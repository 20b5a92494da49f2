#include "io/text_token.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace crowdsynth {

std::string quote_token(std::string_view s, size_t max_chars) {
  std::string out = "'";
  for (size_t i = 0; i < s.size() && i < max_chars; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  if (s.size() > max_chars) out += "...";
  return out + "'";
}

NumberStatus parse_decimal(std::string_view s, double& out) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, out, std::chars_format::general);
  if (ec == std::errc::invalid_argument || ptr != end) return NumberStatus::Syntax;
  if (ec == std::errc::result_out_of_range) {
    const size_t e = s.find_first_of("eE");
    if (e != std::string_view::npos && e + 1 < s.size() && s[e + 1] == '-') {
      out = s[0] == '-' ? -0.0 : 0.0;
      return NumberStatus::Ok;
    }
    return NumberStatus::OutOfRange;
  }
  if (!std::isfinite(out)) return NumberStatus::NotFinite;
  return NumberStatus::Ok;
}

}  // namespace crowdsynth
