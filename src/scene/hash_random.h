// Random numbers for flock expansion, from an integer hash rather than a
// std:: distribution: those differ between standard library versions, and a
// scene must expand to the same birds everywhere. Counter-based (a pure
// function of seed, bird and channel), so bird k does not depend on how many
// numbers the birds before it drew.
#pragma once

#include <cstdint>

namespace wingbeat::scene {

// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijection with good
// avalanche, enough to decorrelate neighbouring counters.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform in [0, 1), from the top 53 bits so every double is exact.
constexpr double unit_random(std::uint64_t seed, std::uint64_t item, std::uint64_t channel) {
  const std::uint64_t h = mix64(mix64(mix64(seed) ^ item) ^ channel);
  return static_cast<double>(h >> 11) * 0x1p-53;
}

}  // namespace wingbeat::scene
