// The Embree ISA this machine's CPU gets when none is pinned, without making
// an Embree device: `wingbeat farm` writes it into the farm's script so that
// nodes with other CPUs render the same bytes.
#pragma once

#include <string>

namespace wingbeat::render {

// "avx512", "avx2", "avx", "sse4.2" or "sse2": the best Debian's Embree has
// kernels for and the CPU supports (as embree_world.cpp reports it).
std::string cpu_isa();

}  // namespace wingbeat::render
