#pragma once
// Words of the project's line-based text formats (BVH, `view --script` files) as the parsers
// read them and as their error messages show them.
#include <string>
#include <string_view>

namespace crowdsynth {

// A word as an error message shows it: in single quotes, at most `max_chars` bytes (then
// "..."), every byte outside printable ASCII written as \xNN, so binary input stays one
// readable line. An empty word is ''.
std::string quote_token(std::string_view s, size_t max_chars = 40);

enum class NumberStatus { Ok, Syntax, NotFinite, OutOfRange };

// Parses the whole word as a decimal number (std::from_chars, so independent of the locale and
// without hexadecimal; an optional leading '+' is accepted). Values that underflow to zero are
// accepted as zero; NaN and infinities are NotFinite, overflow is OutOfRange, anything else
// that is not exactly one number is Syntax. `out` is only meaningful for Ok.
NumberStatus parse_decimal(std::string_view s, double& out);

}  // namespace crowdsynth
