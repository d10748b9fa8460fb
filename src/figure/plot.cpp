#include "figure/plot.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "figure/canvas.h"
#include "figure/plot_axis.h"
#include "figure/plot_modes.h"
#include "figure/text.h"
#include "frames/frame_writer.h"

namespace wingbeat::image {
namespace {

// Sizes in pixels, for the default 1600 x 1000 page.
constexpr int kTitleSize = 24, kPanelTitleSize = 17, kTickSize = 14, kAxisLabelSize = 15,
              kLegendSize = 14, kModeSize = 13;
constexpr int kMargin = 22;
constexpr int kPanelsTop = 70;     // below the page title
constexpr int kHeaderHeight = 30;  // panel title and legend
constexpr int kPanelGap = 14;
constexpr int kBottomHeight = 74;  // time ticks and "time (s)"
constexpr int kModeBand = 22;      // mode names, above the curves
constexpr int kTickLength = 5;
constexpr double kLineWidth = 2.0;

constexpr Rgb kWhite = {1, 1, 1}, kBlack = {0, 0, 0};
constexpr Rgb kTitleInk = {0.10f, 0.10f, 0.12f}, kLabelInk = {0.22f, 0.22f, 0.25f},
              kTickInk = {0.30f, 0.30f, 0.33f}, kFrameInk = {0.58f, 0.58f, 0.60f};

struct PanelLayout {
  int header_baseline = 0;
  Rect area;              // shaded plot area: mode band on top of the data
  Rect styles;            // the style band under the modes' (empty without styles)
  Rect data;              // where the curves are drawn
  double lo = 0, hi = 1;  // degrees at data.y1 and data.y0
  AxisTicks ticks;
  double y_of(double v) const { return data.y1 - (v - lo) / (hi - lo) * data.height(); }
};

void check(const PlotData& data, const PlotSize& size) {
  if (data.panels.empty()) throw PlotError("plot: no panels to draw");
  if (data.time_s.empty()) throw PlotError("plot: no time samples");
  for (const PlotPanel& panel : data.panels)
    for (const PlotSeries& s : panel.series)
      if (s.values.size() != data.time_s.size())
        throw PlotError("plot: series \"" + s.name + "\" of panel \"" + panel.title + "\" has " +
                        std::to_string(s.values.size()) + " values for " +
                        std::to_string(data.time_s.size()) + " time samples");
  const int n = int(data.panels.size());
  const int needed = kPanelsTop + kBottomHeight +
                     n * (kHeaderHeight + (data.styles.empty() ? 1 : 2) * kModeBand + 60) +
                     (n - 1) * kPanelGap;
  if (size.width < 400 || size.height < needed)
    throw PlotError("plot: " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                    " is too small for " + std::to_string(n) + " panels (needs at least 400x" +
                    std::to_string(needed) + ")");
}

// The panel's value range: all its samples and 0 (the wing's neutral
// position, which the eye wants to find), with a little headroom.
void value_range(const PlotPanel& panel, double& lo, double& hi) {
  lo = 0;
  hi = 0;
  for (const PlotSeries& s : panel.series)
    for (double v : s.values)
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  if (hi - lo < 1e-9) {
    lo -= 1;
    hi += 1;
  }
  const double pad = 0.06 * (hi - lo);
  lo -= pad;
  hi += pad;
}

std::vector<PanelLayout> layout_panels(const PlotData& data, const PlotSize& size) {
  const int n = int(data.panels.size());
  const int band = data.modes.empty() ? 0 : kModeBand;
  const int style_band = data.styles.empty() ? 0 : kModeBand;
  const int total = size.height - kPanelsTop - kBottomHeight - (n - 1) * kPanelGap;
  std::vector<PanelLayout> panels(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    PanelLayout& p = panels[std::size_t(i)];
    // Spread the remainder so that panels differ by at most one pixel.
    const int top = kPanelsTop + i * (kPanelGap) + total * i / n;
    const int bottom = kPanelsTop + i * (kPanelGap) + total * (i + 1) / n;
    p.header_baseline = top + kHeaderHeight - 9;
    p.area = {0, top + kHeaderHeight, 0, bottom};
    p.styles = {0, p.area.y0 + band, 0, p.area.y0 + band + style_band};
    p.data = {0, p.styles.y1, 0, bottom};
    value_range(data.panels[std::size_t(i)], p.lo, p.hi);
    p.ticks = nice_ticks(p.lo, p.hi, p.data.height(), 34, StepLadder::Degrees);
  }
  return panels;
}

std::string degrees_label(double v, int decimals) {
  return tick_label(v, decimals) + "\u00b0";
}

// Modes present, in the order the page legend lists them.
std::vector<std::string> modes_present(const std::vector<ModeSpan>& spans) {
  std::vector<std::string> modes;
  auto add = [&](const std::string& m) {
    if (!m.empty() && std::find(modes.begin(), modes.end(), m) == modes.end()) modes.push_back(m);
  };
  for (const ModeSpan& s : spans) {
    if (auto blend = split_blend(s.mode)) {
      add(blend->first);
      add(blend->second);
    } else {
      add(s.mode);
    }
  }
  return modes;
}

class PlotPainter {
 public:
  PlotPainter(const PlotData& data, const PlotSize& size)
      : data_(data), canvas_(size.width, size.height, kWhite) {
    panels_ = layout_panels(data, size);
    t0_ = *std::min_element(data.time_s.begin(), data.time_s.end());
    t1_ = *std::max_element(data.time_s.begin(), data.time_s.end());
    if (t1_ - t0_ < 1e-9) t1_ = t0_ + 1;

    // The y labels decide where the data starts; every panel starts there so
    // that the shared time axis lines up.
    int widest = 0;
    for (const PanelLayout& p : panels_)
      for (double v : p.ticks.values)
        widest =
            std::max(widest, measure_text(degrees_label(v, p.ticks.decimals), kTickSize).width());
    const int axis_label = measure_text("Hg", kAxisLabelSize).height();
    left_ = kMargin + axis_label + 14 + widest + kTickLength + 6;
    right_ = size.width - kMargin - 8;
    for (PanelLayout& p : panels_) {
      p.area.x0 = p.data.x0 = left_;
      p.area.x1 = p.data.x1 = right_;
    }

    // Time labels at least their own width plus a gap apart.
    const std::string longest = tick_label(t1_, 2) + "  ";
    time_ticks_ = nice_ticks(t0_, t1_, right_ - left_,
                             std::max(70, measure_text(longest, kTickSize).width() + 30),
                             StepLadder::Decimal);
  }

  FrameImage paint() {
    draw_page_title();
    for (std::size_t i = 0; i < panels_.size(); ++i) draw_panel(i);
    draw_time_axis();
    return canvas_.to_frame_image();
  }

 private:
  double x_of(double t) const { return left_ + (t - t0_) / (t1_ - t0_) * (right_ - left_); }
  int px(double x) const { return int(std::lround(x)); }

  void draw_page_title() {
    auto& buf = canvas_.buffer();
    draw_text(buf, left_, kMargin + cap_height(kTitleSize) + 4, data_.title, kTitleSize, kTitleInk);
    // Mode legend, right-aligned on the title's line: swatch then name.
    const int y = kMargin + cap_height(kTitleSize) / 2 + 4;
    int x = right_;
    std::vector<std::string> modes = modes_present(data_.modes);
    for (const std::string& style : modes_present(data_.styles))
      if (std::find(modes.begin(), modes.end(), style) == modes.end()) modes.push_back(style);
    for (auto it = modes.rbegin(); it != modes.rend(); ++it) {
      const ModeStyle style = mode_style(*it);
      const int w = measure_text(*it, kLegendSize).width();
      draw_text(buf, x, y, *it, kLegendSize, kLabelInk, Align::Right, Anchor::Middle);
      x -= w + 8;
      canvas_.fill({x - 16, y - 8, x, y + 8}, style.shade);
      draw_outline({x - 16, y - 8, x, y + 8}, style.ink, 0.35f);
      x -= 16 + 22;
    }
  }

  void draw_outline(const Rect& r, const Rgb& color, float opacity) {
    canvas_.blend({r.x0, r.y0, r.x1, r.y0 + 1}, color, opacity);
    canvas_.blend({r.x0, r.y1 - 1, r.x1, r.y1}, color, opacity);
    canvas_.blend({r.x0, r.y0 + 1, r.x0 + 1, r.y1 - 1}, color, opacity);
    canvas_.blend({r.x1 - 1, r.y0 + 1, r.x1, r.y1 - 1}, color, opacity);
  }

  void draw_modes(const PanelLayout& p) {
    for (const ModeSpan& span : data_.modes) {
      const int x0 = std::max(left_, px(x_of(span.t0)));
      const int x1 = std::min(right_, px(x_of(span.t1)));
      if (x1 <= x0) continue;
      const Rect r{x0, p.area.y0, x1, p.area.y1};
      const auto blend = split_blend(span.mode);
      Rgb ink;
      if (blend) {
        canvas_.fill_gradient(r, mode_style(blend->first).shade, mode_style(blend->second).shade);
        ink = mode_style(blend->second).ink;
      } else {
        canvas_.fill(r, mode_style(span.mode).shade);
        ink = mode_style(span.mode).ink;
      }
      if (p.styles.y0 == p.area.y0) continue;  // no band for names
      // The full name if it fits, else a blend's target alone, else nothing.
      std::vector<std::string> names = {span.mode};
      if (blend) names.push_back("\u2192" + blend->second);
      for (const std::string& name : names) {
        if (measure_text(name, kModeSize).width() + 10 > x1 - x0) continue;
        draw_text(canvas_.buffer(), (x0 + x1) / 2, (p.area.y0 + p.styles.y0) / 2 + 1, name,
                  kModeSize, ink, Align::Center, Anchor::Middle);
        break;
      }
    }
  }

  // The style band: each stretch in its style's shade, named where it fits.
  void draw_styles(const PanelLayout& p) {
    for (const ModeSpan& span : data_.styles) {
      const int x0 = std::max(left_, px(x_of(span.t0)));
      const int x1 = std::min(right_, px(x_of(span.t1)));
      if (x1 <= x0 || p.styles.y1 <= p.styles.y0) continue;
      const ModeStyle style = mode_style(span.mode);
      canvas_.fill({x0, p.styles.y0, x1, p.styles.y1}, style.shade);
      canvas_.blend({x0, p.styles.y1 - 1, x1, p.styles.y1}, style.ink, 0.35f);
      if (measure_text(span.mode, kModeSize).width() + 10 > x1 - x0) continue;
      draw_text(canvas_.buffer(), (x0 + x1) / 2, (p.styles.y0 + p.styles.y1) / 2 + 1, span.mode,
                kModeSize, style.ink, Align::Center, Anchor::Middle);
    }
  }

  void draw_grid(const PanelLayout& p) {
    for (double v : p.ticks.values) {
      const int y = px(p.y_of(v));
      canvas_.blend({p.data.x0, y, p.data.x1, y + 1}, kBlack, std::fabs(v) < 1e-9 ? 0.38f : 0.10f);
    }
    for (double t : time_ticks_.values) {
      const int x = std::min(px(x_of(t)), right_ - 1);
      canvas_.blend({x, p.data.y0, x + 1, p.data.y1}, kBlack, 0.10f);
    }
  }

  void draw_curves(const PanelLayout& p, const PlotPanel& panel) {
    std::vector<Point> points(data_.time_s.size());
    for (const PlotSeries& s : panel.series) {
      for (std::size_t i = 0; i < points.size(); ++i) {
        const double v = s.values[i];
        points[i] = std::isfinite(v) ? Point{x_of(data_.time_s[i]), p.y_of(v)}
                                     : Point{std::numeric_limits<double>::quiet_NaN(), 0};
      }
      canvas_.polyline(points, s.color, kLineWidth, p.area);
    }
  }

  void draw_legend(const PanelLayout& p, const PlotPanel& panel) {
    auto& buf = canvas_.buffer();
    const int y = p.header_baseline - cap_height(kLegendSize) / 2;
    int x = right_;
    for (auto it = panel.series.rbegin(); it != panel.series.rend(); ++it) {
      draw_text(buf, x, p.header_baseline, it->name, kLegendSize, kLabelInk, Align::Right);
      x -= measure_text(it->name, kLegendSize).width() + 8;
      const Point sample[] = {{x - 26.0, y + 0.5}, {double(x), y + 0.5}};
      canvas_.polyline(sample, it->color, kLineWidth + 1, {x - 30, y - 4, x + 2, y + 5});
      x -= 26 + 24;
    }
  }

  void draw_value_axis(const PanelLayout& p, const PlotPanel& panel) {
    auto& buf = canvas_.buffer();
    for (double v : p.ticks.values) {
      const int y = px(p.y_of(v));
      canvas_.fill({left_ - kTickLength, y, left_, y + 1}, kFrameInk);
      draw_text(buf, left_ - kTickLength - 5, y, degrees_label(v, p.ticks.decimals), kTickSize,
                kTickInk, Align::Right, Anchor::Middle);
    }
    const std::string label = panel.y_label.empty() ? "degrees" : panel.y_label;
    const int label_x = kMargin + measure_text("Hg", kAxisLabelSize).height() / 2;
    draw_vertical_text(buf, label_x, (p.data.y0 + p.data.y1) / 2, label, kAxisLabelSize, kLabelInk);
  }

  void draw_panel(std::size_t i) {
    const PanelLayout& p = panels_[i];
    const PlotPanel& panel = data_.panels[i];
    draw_modes(p);
    draw_styles(p);
    draw_grid(p);
    draw_curves(p, panel);
    draw_outline(p.area, kFrameInk, 1.0f);
    draw_value_axis(p, panel);
    draw_text(canvas_.buffer(), left_, p.header_baseline, panel.title, kPanelTitleSize, kTitleInk);
    draw_legend(p, panel);
  }

  // Tick marks under every panel; numbers and the axis name under the last.
  void draw_time_axis() {
    for (const PanelLayout& p : panels_)
      for (double t : time_ticks_.values) {
        const int x = std::min(px(x_of(t)), right_ - 1);
        canvas_.fill({x, p.area.y1, x + 1, p.area.y1 + kTickLength}, kFrameInk);
      }
    const int bottom = panels_.back().area.y1;
    auto& buf = canvas_.buffer();
    for (double t : time_ticks_.values)
      draw_text(buf, px(x_of(t)), bottom + kTickLength + 6 + cap_height(kTickSize),
                tick_label(t, time_ticks_.decimals), kTickSize, kTickInk, Align::Center);
    draw_text(buf, (left_ + right_) / 2, bottom + 56, "time (s)", kAxisLabelSize, kLabelInk,
              Align::Center);
  }

  const PlotData& data_;
  Canvas canvas_;
  std::vector<PanelLayout> panels_;
  double t0_ = 0, t1_ = 1;
  int left_ = 0, right_ = 0;
  AxisTicks time_ticks_;
};

}  // namespace

FrameImage draw_plot(const PlotData& data, const PlotSize& size) {
  check(data, size);
  font_path();  // fail before any drawing when the labels cannot be drawn
  return PlotPainter(data, size).paint();
}

void write_plot(const std::string& path, const PlotData& data, const PlotSize& size) {
  FrameMetadata metadata;
  metadata.scene = data.title;
  write_frame(path, draw_plot(data, size), metadata, WriteOptions{.alpha = false});
}

}  // namespace wingbeat::image
