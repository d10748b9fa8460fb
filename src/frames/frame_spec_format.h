// Frame selections written back as text, in the syntax parse_frame_spec
// reads: for farm tasks' --frames and for `check`'s list of frames to redo.
#pragma once

#include <string>
#include <vector>

namespace wingbeat::image {

// The shortest-reading spec of sorted, distinct frames: runs of three or more
// at one step become "a-b" (step 1) or "a-bxN", the rest single numbers:
// {1,2,3,7,9,11,13} -> "1-3,7-13x2". parse_frame_spec gives the frames back.
std::string format_frame_spec(const std::vector<int>& frames);

}  // namespace wingbeat::image
