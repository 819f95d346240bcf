// The 64-bit FNV-1a hash of a text: a fingerprint for change detection (a sweep's inputs, a batch job's
// arguments) and a seed's ingredient, not security.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace tubeswarm {

inline std::uint64_t fnv1a(const std::string& text) {
  constexpr std::uint64_t kOffset = 14695981039346656037ull, kPrime = 1099511628211ull;
  std::uint64_t h = kOffset;
  for (unsigned char c : text) h = (h ^ c) * kPrime;
  return h;
}

// fnv1a(text) as 16 hex digits.
inline std::string digest(const std::string& text) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(text)));
  return hex;
}

}  // namespace tubeswarm
