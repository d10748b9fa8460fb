#include "render/cryptomatte.h"

#include <murmurhash.h>

#include <cstdio>
#include <cstring>

#include "util/json_text.h"

namespace wingbeat::render {

std::uint32_t cryptomatte_hash(std::string_view name) {
  std::uint32_t out[1] = {0};
  lmmh_x86_32(name.data(), static_cast<unsigned>(name.size()), 0, out);
  return out[0];
}

float cryptomatte_float(std::uint32_t hash) {
  const std::uint32_t exponent = hash >> 23 & 255;
  if (exponent == 0 || exponent == 255) hash ^= 1u << 23;
  float f;
  std::memcpy(&f, &hash, 4);
  return f;
}

std::string cryptomatte_hex(float id) {
  std::uint32_t bits;
  std::memcpy(&bits, &id, 4);
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08x", bits);
  return hex;
}

std::string cryptomatte_key(std::string_view type_name) {
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08x", cryptomatte_hash(type_name));
  return std::string(hex, 7);
}

std::string cryptomatte_manifest(const std::vector<std::string>& names) {
  std::string json = "{";
  for (const std::string& name : names) {
    if (json.size() > 1) json += ",";
    json += image::json_string(name) + ":\"" +
            cryptomatte_hex(cryptomatte_float(cryptomatte_hash(name))) + "\"";
  }
  return json + "}";
}

}  // namespace wingbeat::render
