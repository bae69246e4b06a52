#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace visual_collision_learning {

/// 64-bit FNV-1a of `size` bytes: offset basis 14695981039346656037, prime 1099511628211. Every model file
/// ends with it, so that an edited or truncated file is refused rather than half read.
std::uint64_t fnv1a64(const void* data, std::size_t size);

/// `value` as 16 lower-case hex digits.
std::string toHex64(std::uint64_t value);

}  // namespace visual_collision_learning
