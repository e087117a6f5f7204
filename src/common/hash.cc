#include "sigel/common/hash.h"

#include <cstdint>
#include <span>
#include <string_view>

namespace sigel {

namespace {

constexpr std::uint64_t kFnvPrime = 0x100000001b3ULL;

std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t Fnv1a64(std::span<const std::uint8_t> bytes, std::uint64_t h) {
  for (std::uint8_t b : bytes) h = (h ^ b) * kFnvPrime;
  return h;
}

std::uint64_t Fnv1a64(std::string_view text, std::uint64_t h) {
  for (char c : text) h = (h ^ static_cast<std::uint8_t>(c)) * kFnvPrime;
  return h;
}

Hash128 Hash128Of(std::span<const std::uint8_t> bytes) {
  std::uint64_t a = 0x243f6a8885a308d3ULL;  // digits of pi: any fixed, distinct lane seeds do
  std::uint64_t b = 0x13198a2e03707344ULL;
  auto fold = [&a, &b](std::uint64_t w) {
    a = Mix(a ^ w) + 0x9e3779b97f4a7c15ULL;
    b = Mix(b + w * 0xd6e8feb86659fd93ULL) ^ 0xa0761d6478bd642fULL;
  };
  std::size_t i = 0;
  for (; i + 8 <= bytes.size(); i += 8) {
    std::uint64_t w = 0;
    for (std::size_t k = 0; k < 8; ++k) w |= static_cast<std::uint64_t>(bytes[i + k]) << (8 * k);
    fold(w);
  }
  std::uint64_t tail = 0;
  for (std::size_t k = 0; i + k < bytes.size(); ++k) tail |= static_cast<std::uint64_t>(bytes[i + k]) << (8 * k);
  fold(tail);
  fold(static_cast<std::uint64_t>(bytes.size()));
  return {Mix(a), Mix(b ^ a)};
}

}  // namespace sigel
