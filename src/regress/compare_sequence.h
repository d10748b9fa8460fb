// What `wingbeat compare A B` compares: two images, or two frame sequences
// paired by frame number.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace wingbeat::image {

// Arguments that do not make a comparison: a sequence against one image, or
// a folder in which two files carry the same frame number.
struct CompareInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One comparison to make. A path is empty where that side has no file for
// the frame (a frame missing from one sequence).
struct ComparePair {
  std::optional<int> frame;  // nullopt when two single images are compared
  std::string a, b;
};

// A frame pattern ('#' runs or printf "%04d", as render writes them) or a
// folder.
bool is_sequence(const std::string& arg);

// The frames of a sequence, by number. A pattern matches the files its
// expansion names exactly ("f.####.png" takes f.0007.png, not f.7.png); a
// folder takes every image file not hidden, numbered by the last run of
// digits in its name. Files without a number are skipped. Throws
// CompareInputError for two files with one number, ReadError for a missing
// folder.
std::map<int, std::string> list_sequence(const std::string& arg);

// The pairs to compare, sorted by frame. Two images give one pair; an image
// and a folder pair the image with the folder's file of the same name, as
// idiff does; two sequences give the union of their frames. A sequence that
// finds no frames is a ReadError: more likely a typo than an empty render.
std::vector<ComparePair> match_inputs(const std::string& a, const std::string& b);

}  // namespace wingbeat::image
