// `compare --json FILE`: the run for machines. Numbers are JSON numbers; an
// infinite value (a PSNR of identical images, a threshold left infinite) is
// null, which JSON has instead of infinity.
#pragma once

#include <string>

#include "regress/compare_run.h"

namespace wingbeat::image {

std::string comparison_json(const CompareRun& run);

}  // namespace wingbeat::image
