// SplitMix64's finaliser (Steele, Lea and Flood 2014): every input bit moves every output bit. The hash of
// counter-based random streams: a sweep's seeds (sweep/sweep_plan.cpp) and the decentralized controller's
// message losses (consensus.cpp), each a function of its inputs alone.
#pragma once

#include <cstdint>

namespace tubeswarm {

inline std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

}  // namespace tubeswarm
