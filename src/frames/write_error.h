// The one error every image write reports: a frame either lands complete
// under its final name or the caller hears why it did not.
#pragma once

#include <stdexcept>

namespace wingbeat::image {

struct WriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace wingbeat::image
