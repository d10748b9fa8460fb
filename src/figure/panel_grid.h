// Stills made of several renders: a labelled grid of panels (a contact sheet
// like Fig. 5.1's sequence, or a side-by-side comparison) with a title.
#pragma once

#include <string>
#include <vector>

#include "frames/frame_image.h"

namespace wingbeat::image {

struct Panel {
  FrameImage image;                 // every panel the same size
  std::vector<std::string> labels;  // lines drawn under the panel
};

struct PanelRect {
  int x = 0, y = 0, width = 0, height = 0;
};

struct GridLayout {
  int columns = 1, rows = 1;
  int width = 0, height = 0;          // the whole still
  std::vector<PanelRect> panels;      // where each panel's image sits
  std::vector<PanelRect> label_boxes; // where its labels are written
  PanelRect title;
  int label_size = 15, title_size = 22;  // px, sized to the panels and the still
};

inline constexpr int kGridMargin = 10;
inline constexpr int kLabelSize = 15;  // px, the largest (image::label_size_for)
inline constexpr int kTitleSize = 22;

// Where everything goes for `count` panels of panel_w × panel_h with
// `label_lines` lines each, in `columns` columns (0 = as square as fits).
GridLayout grid_layout(int count, int panel_w, int panel_h, int label_lines, int columns,
                       bool title);

// The panels composed on a dark background, labels in white, the title on
// top; labels and title sized to the panels and cut with "…" to their
// boxes, an empty title leaves no title row. The result keeps each panel's ID channel in place
// (other AOVs are dropped). Throws FontError when the label font is missing.
FrameImage compose_grid(const std::vector<Panel>& panels, int columns, const std::string& title);

// A title written onto a single render (a strobe), in its top-left corner,
// sized to the image and cut with "…" to its width; "" draws none.
void draw_title(FrameImage& image, const std::string& title);

}  // namespace wingbeat::image
