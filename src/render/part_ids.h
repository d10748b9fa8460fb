// The two numberings of a (bird, part): the frame's ID channel and the
// Embree user primitive. Each is written and read through this header only.
#pragma once

#include "motion/rig.h"

namespace wingbeat::render {

struct BirdPart {
  int bird = 0, part = 0;
};

// The ID channel: 8 slots per bird (7 parts and one spare, so a bird's IDs
// start at a multiple of 8 plus 1) and 0 for "no bird". Stored as a float in
// the EXR, exact up to 2^24 / 8 birds.
inline constexpr int kIdSlotsPerBird = 8;
static_assert(motion::kPartCount < kIdSlotsPerBird);

inline int frame_id(int bird, int part) {
  return bird * kIdSlotsPerBird + part + 1;
}
// The inverse of frame_id for an ID > 0.
inline BirdPart bird_part_of_frame_id(int id) {
  return {(id - 1) / kIdSlotsPerBird, (id - 1) % kIdSlotsPerBird};
}

// The Embree primitive index of the parts' user geometry: every bird's parts
// in a row, so instance arrays are indexed by it directly.
inline unsigned part_primitive(int bird, int part) {
  return static_cast<unsigned>(bird * motion::kPartCount + part);
}
// The inverse of part_primitive.
inline BirdPart bird_part_of_primitive(unsigned primitive) {
  const int p = static_cast<int>(primitive);
  return {p / motion::kPartCount, p % motion::kPartCount};
}

}  // namespace wingbeat::render
