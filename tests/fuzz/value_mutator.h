#pragma once
// Value-level mutation for the libFuzzer targets (issue 18: "fuzzing of meaning, not only
// syntax"): libFuzzer's own mutations flip bytes, which mostly breaks the syntax; these keep a file
// well-formed and change what a number says. Half of the mutations are libFuzzer's
// (LLVMFuzzerMutate), half one of:
//   text    replace a number with an extreme token (denormals, float/double max and their
//           negatives, NaN written as 1e999, huge counts, 2^31, 2^64, -1, 0) or swap two numbers
//           (a reversed range: [lo, hi] -> [hi, lo]);
//   binary  overwrite an aligned 4- or 8-byte field with an extreme float, double or count.
// A target defines LLVMFuzzerCustomMutator by calling mutate_text_values or
// mutate_binary_values; binary formats with checksums pass a function that recomputes them, so
// the mutated values reach the value checks instead of stopping at the checksum.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <functional>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

namespace crowdsynth::fuzz {

inline const std::vector<std::string>& extreme_tokens() {
  static const std::vector<std::string> t = {"1e-310",
                                             "4.9e-324",
                                             "1e-46",
                                             "1e-300",
                                             "1e-9",
                                             "3.4028235e38",
                                             "-3.4028235e38",
                                             "3.5e38",
                                             "1.7976931348623157e308",
                                             "-1.7976931348623157e308",
                                             "1e999",
                                             "-1e999",
                                             "0",
                                             "-0",
                                             "-1",
                                             "2147483647",
                                             "2147483648",
                                             "4294967295",
                                             "4294967296",
                                             "18446744073709551615",
                                             "18446744073709551616",
                                             "1000000",
                                             "1e6",
                                             "1e7",
                                             "100000000",
                                             "-2147483649",
                                             "0.5",
                                             "1e-4"};
  return t;
}

// Spans [begin, end) of the numbers in text (an optional sign, digits, '.', an exponent).
inline std::vector<std::pair<size_t, size_t>> number_spans(const uint8_t* d, size_t n) {
  std::vector<std::pair<size_t, size_t>> out;
  auto digit = [&](size_t i) { return i < n && d[i] >= '0' && d[i] <= '9'; };
  for (size_t i = 0; i < n;) {
    const bool sign = (d[i] == '-' || d[i] == '+') &&
                      (digit(i + 1) || (i + 2 < n && d[i + 1] == '.' && digit(i + 2)));
    if (!digit(i) && !sign && !(d[i] == '.' && digit(i + 1))) {
      ++i;
      continue;
    }
    size_t j = i + (sign ? 1 : 0);
    while (j < n && (digit(j) || d[j] == '.')) ++j;
    if (j < n && (d[j] == 'e' || d[j] == 'E')) {
      size_t k = j + 1;
      if (k < n && (d[k] == '-' || d[k] == '+')) ++k;
      if (digit(k)) {
        j = k;
        while (digit(j)) ++j;
      }
    }
    out.push_back({i, j});
    i = j;
  }
  return out;
}

inline size_t replace_span(uint8_t* data, size_t size, size_t max_size, size_t b, size_t e,
                           const std::string& with) {
  const size_t new_size = size - (e - b) + with.size();
  if (new_size > max_size) return 0;
  std::memmove(data + b + with.size(), data + e, size - e);
  std::memcpy(data + b, with.data(), with.size());
  return new_size;
}

inline size_t mutate_text_values(uint8_t* data, size_t size, size_t max_size, unsigned seed) {
  std::mt19937 rng(seed);
  const auto spans = number_spans(data, size);
  if (spans.empty() || rng() % 2 == 0) return LLVMFuzzerMutate(data, size, max_size);
  const auto [b, e] = spans[rng() % spans.size()];
  if (rng() % 4 == 0 && spans.size() >= 2) {  // a reversed range: swap two numbers
    const auto [b2, e2] = spans[rng() % spans.size()];
    if (b2 == b) return size;
    const std::string first(data + b, data + e), second(data + b2, data + e2);
    const bool later = b2 > b;
    // Replace the later span first so the earlier one's offsets stay valid.
    size_t n = size;
    if (later) {
      n = replace_span(data, n, max_size, b2, e2, first);
      if (n) n = replace_span(data, n, max_size, b, e, second);
    } else {
      n = replace_span(data, n, max_size, b, e, second);
      if (n) n = replace_span(data, n, max_size, b2, e2, first);
    }
    return n ? n : size;
  }
  const auto& tokens = extreme_tokens();
  const size_t n = replace_span(data, size, max_size, b, e, tokens[rng() % tokens.size()]);
  return n ? n : size;
}

// `reseal` recomputes a format's checksums in place (may be empty).
inline size_t mutate_binary_values(uint8_t* data, size_t size, size_t max_size, unsigned seed,
                                   const std::function<void(uint8_t*, size_t)>& reseal) {
  std::mt19937 rng(seed);
  size_t n = size;
  if (size < 8 || rng() % 2 == 0) {
    n = LLVMFuzzerMutate(data, size, max_size);
  } else {
    const size_t at = (rng() % (size / 4)) * 4;
    const float floats[] = {1e-45f,
                            1e-38f,
                            3.4028235e38f,
                            -3.4028235e38f,
                            0.0f,
                            -0.0f,
                            1e-9f,
                            1e9f,
                            std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::infinity()};
    const double doubles[] = {4.9e-324, 1e-300, 1e-9, 1.7976931348623157e308, -1.0, 0.0, 1e300};
    const uint32_t counts[] = {0u,          1u,       0x7fffffffu, 0x80000000u,
                               0xffffffffu, 1000000u, 65536u,      4097u};
    switch (rng() % 3) {
      case 0: {
        const float v = floats[rng() % std::size(floats)];
        std::memcpy(data + at, &v, 4);
        break;
      }
      case 1:
        if (at + 8 <= size) {
          const double v = doubles[rng() % std::size(doubles)];
          std::memcpy(data + at, &v, 8);
        }
        break;
      default: {
        const uint32_t v = counts[rng() % std::size(counts)];
        std::memcpy(data + at, &v, 4);
      }
    }
  }
  if (reseal && rng() % 8 != 0) reseal(data, n);  // now and then the damaged checksum itself
  return n;
}

}  // namespace crowdsynth::fuzz
