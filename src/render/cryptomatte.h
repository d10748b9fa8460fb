// Cryptomatte IDs (the open Cryptomatte specification 1.2.0 by Psyop):
// names hashed with MurmurHash3_x86_32 (seed 0) over their UTF-8 bytes,
// the hash stored as a float whose exponent is kept off 0 and 255.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace wingbeat::render {

// MurmurHash3_x86_32 of the bytes of `name`, seed 0 (Debian's libmurmurhash).
std::uint32_t cryptomatte_hash(std::string_view name);

// The spec's hash_to_float: the bits of `hash`, with bit 23 toggled where the
// exponent would be 0 (zero, subnormal) or 255 (inf, NaN).
float cryptomatte_float(std::uint32_t hash);

// The 8 hex digits of the float's bits, as the manifest writes IDs.
std::string cryptomatte_hex(float id);

// The metadata key of a type name: the first 7 hex digits of its hash (the
// spec's suggestion, so the key stays the same from shot to shot).
std::string cryptomatte_key(std::string_view type_name);

// {"name":"hex", ...} for the names, in the order given.
std::string cryptomatte_manifest(const std::vector<std::string>& names);

}  // namespace wingbeat::render
