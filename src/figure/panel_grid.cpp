#include "figure/panel_grid.h"

#include <OpenImageIO/imagebuf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "figure/text.h"
#include "figure/text_fit.h"

namespace wingbeat::image {
namespace {

constexpr float kBackground = 0.012f;  // linear: a dark grey that does not compete
int line_height(int label_size) {
  return label_size + 6;
}

OIIO::ImageBuf to_buffer(const FrameImage& img) {
  OIIO::ImageBuf buf(OIIO::ImageSpec(img.width, img.height, 4, OIIO::TypeDesc::FLOAT));
  std::memcpy(buf.localpixels(), img.rgba.data(), img.rgba.size() * sizeof(float));
  return buf;
}

void from_buffer(const OIIO::ImageBuf& buf, FrameImage& img) {
  std::memcpy(img.rgba.data(), buf.localpixels(), img.rgba.size() * sizeof(float));
}

}  // namespace

GridLayout grid_layout(int count, int panel_w, int panel_h, int label_lines, int columns,
                       bool title) {
  if (count < 1) throw std::invalid_argument("a grid needs at least one panel");
  GridLayout g;
  g.columns = columns > 0 ? std::min(columns, count)
                          : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(count))));
  g.rows = (count + g.columns - 1) / g.columns;
  g.label_size = label_size_for(panel_w);
  const int cell_w = panel_w + kGridMargin;
  g.width = g.columns * cell_w + kGridMargin;
  g.title_size = title_size_for(g.width);
  const int label_h = label_lines * line_height(g.label_size) + (label_lines > 0 ? 4 : 0);
  const int title_h = title ? g.title_size + 2 * kGridMargin : 0;
  const int cell_h = panel_h + label_h + kGridMargin;
  g.height = title_h + g.rows * cell_h + kGridMargin;
  g.title = {kGridMargin, kGridMargin, g.width - 2 * kGridMargin, title_h};
  for (int i = 0; i < count; ++i) {
    const int x = kGridMargin + (i % g.columns) * cell_w;
    const int y = title_h + kGridMargin + (i / g.columns) * cell_h;
    g.panels.push_back({x, y, panel_w, panel_h});
    g.label_boxes.push_back({x, y + panel_h, panel_w, label_h});
  }
  return g;
}

FrameImage compose_grid(const std::vector<Panel>& panels, int columns, const std::string& title) {
  if (panels.empty()) throw std::invalid_argument("a grid needs at least one panel");
  const int pw = panels[0].image.width, ph = panels[0].image.height;
  size_t lines = 0;
  for (const Panel& p : panels) {
    if (p.image.width != pw || p.image.height != ph)
      throw std::invalid_argument("grid panels must all be the same size");
    lines = std::max(lines, p.labels.size());
  }
  const GridLayout g = grid_layout(static_cast<int>(panels.size()), pw, ph, static_cast<int>(lines),
                                   columns, !title.empty());
  FrameImage out;
  out.width = g.width;
  out.height = g.height;
  out.rgba.assign(out.pixel_count() * 4, kBackground);
  for (size_t i = 3; i < out.rgba.size(); i += 4) out.rgba[i] = 1;
  out.id.assign(out.pixel_count(), 0.0f);
  for (size_t i = 0; i < panels.size(); ++i) {
    const FrameImage& src = panels[i].image;
    const PanelRect& r = g.panels[i];
    for (int y = 0; y < ph; ++y) {
      const size_t dst = (size_t(r.y + y) * out.width + r.x);
      const size_t from = size_t(y) * pw;
      std::copy_n(&src.rgba[4 * from], 4 * size_t(pw), &out.rgba[4 * dst]);
      if (!src.id.empty()) std::copy_n(&src.id[from], size_t(pw), &out.id[dst]);
    }
  }
  OIIO::ImageBuf buf = to_buffer(out);
  const Rgb ink = {0.9f, 0.9f, 0.9f}, title_ink = {1, 1, 1};
  for (size_t i = 0; i < panels.size(); ++i) {
    const PanelRect& box = g.label_boxes[i];
    const int lh = line_height(g.label_size);
    for (size_t l = 0; l < panels[i].labels.size(); ++l)
      draw_text(buf, box.x + 2, box.y + 4 + int(l) * lh + lh / 2,
                fit_text(panels[i].labels[l], g.label_size, box.width - 4), g.label_size, ink,
                Align::Left, Anchor::Middle);
  }
  if (!title.empty())
    draw_text(buf, g.title.x, g.title.y + g.title.height / 2 - kGridMargin / 2,
              fit_text(title, g.title_size, g.title.width), g.title_size, title_ink, Align::Left,
              Anchor::Middle);
  from_buffer(buf, out);
  return out;
}

void draw_title(FrameImage& image, const std::string& title) {
  if (title.empty()) return;
  OIIO::ImageBuf buf = to_buffer(image);
  const int size = title_size_for(image.width), padding = 6;
  const std::string fitted = fit_text(title, size, image.width - 2 * (kGridMargin + padding));
  if (fitted.empty()) return;
  draw_label(buf, kGridMargin, kGridMargin + size, fitted, size, {1, 1, 1}, {0.02f, 0.02f, 0.025f},
             padding);
  from_buffer(buf, image);
}

}  // namespace wingbeat::image
