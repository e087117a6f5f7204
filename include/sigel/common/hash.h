// The project's hashes, each defined once: FNV-1a 64 for digests that must stay stable (they
// are pinned in tests and stored), and a 128-bit hash for cache keys, where a collision would
// silently reuse a wrong result.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace sigel {

inline constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ULL;

// FNV-1a 64 of `bytes`, continuing from `h` (so that pieces can be chained)
std::uint64_t Fnv1a64(std::span<const std::uint8_t> bytes, std::uint64_t h = kFnvOffset);
std::uint64_t Fnv1a64(std::string_view text, std::uint64_t h = kFnvOffset);

struct Hash128 {
  std::uint64_t hi = 0;
  std::uint64_t lo = 0;
  bool operator==(const Hash128&) const = default;
};

// for unordered containers keyed by a Hash128 (its lanes are already well mixed)
struct Hash128Hasher {
  std::size_t operator()(const Hash128& k) const { return static_cast<std::size_t>(k.lo ^ (k.hi * 31)); }
};

// two independent 64-bit lanes over the little-endian 8-byte words of `bytes` and its length,
// each word folded in by SplitMix64's finaliser
Hash128 Hash128Of(std::span<const std::uint8_t> bytes);

}  // namespace sigel
