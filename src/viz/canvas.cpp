#include "humanoid_mldof/viz/canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <cairo.h>

#include "humanoid_mldof/common/format.h"
#include "humanoid_mldof/common/statistics.h"

namespace humanoid_mldof {
namespace viz {

Color Color::hex(std::uint32_t rgb, double alpha) {
  return Color{((rgb >> 16) & 0xff) / 255.0, ((rgb >> 8) & 0xff) / 255.0, (rgb & 0xff) / 255.0,
               alpha};
}

Color palette(int i) {
  static const std::uint32_t kTab10[10] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                           0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};
  return Color::hex(kTab10[((i % 10) + 10) % 10]);
}

double quantile(std::vector<double> s, double p) {
  if (s.empty()) throw VizError("viz::quantile: empty sample");
  return common::quantile(std::move(s), p);
}

BoxStats boxStats(std::vector<double> s) {
  if (s.empty()) throw VizError("viz::boxStats: empty sample");
  std::sort(s.begin(), s.end());
  BoxStats b;
  b.median = quantile(s, 0.5);
  b.q1 = quantile(s, 0.25);
  b.q3 = quantile(s, 0.75);
  const double lo = b.q1 - 1.5 * (b.q3 - b.q1), hi = b.q3 + 1.5 * (b.q3 - b.q1);
  b.whisker_low = b.q1;
  b.whisker_high = b.q3;
  for (double v : s) {
    if (v < lo || v > hi) {
      b.outliers.push_back(v);
    } else {
      b.whisker_low = std::min(b.whisker_low, v);
      b.whisker_high = std::max(b.whisker_high, v);
    }
  }
  return b;
}

// ------------------------------------------------------------------------------------------------

struct Panel::Item {
  enum class Kind { Polyline, Segments, Points, Circle, Polygon, Text } kind;
  Color fill = Color::none(), stroke = Color::none();
  double width = 1.0;   // line width [px]
  double radius = 0.0;  // Points: [px]; Circle: data units
  double size = 11.0;   // text size [px]
  double align = 0.0;   // text: 0 left, 0.5 centred
  Points2 pts;
  std::vector<std::array<double, 4>> segs;
  std::string text;
};

Panel::Panel(double x, double y, double w, double h) : fx_(x), fy_(y), fw_(w), fh_(h) {}

void Panel::setLimits(double x_min, double x_max, double y_min, double y_max) {
  if (!(x_max > x_min) || !(y_max > y_min) || !std::isfinite(x_min) || !std::isfinite(x_max) ||
      !std::isfinite(y_min) || !std::isfinite(y_max)) {
    throw VizError("viz::Panel::setLimits: need finite limits with min < max");
  }
  has_limits_ = true;
  lim_[0] = x_min;
  lim_[1] = x_max;
  lim_[2] = y_min;
  lim_[3] = y_max;
}

void Panel::include(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) return;
  data_[0] = std::min(data_[0], x);
  data_[1] = std::max(data_[1], x);
  data_[2] = std::min(data_[2], y);
  data_[3] = std::max(data_[3], y);
  if (y > 0) min_positive_y_ = std::min(min_positive_y_, y);
}

double Panel::ty(double y) const {
  if (!log_y_) return y;
  if (y > 0) return std::log10(y);
  return std::log10(min_positive_y_ < 1e300 ? min_positive_y_ : 1e-12);
}

Point2 Panel::toPixel(const Point2& d) const {
  return Point2(sx_ * d.x() + ox_, sy_ * ty(d.y()) + oy_);
}

void Panel::polyline(const Points2& pts, Color color, double width_px) {
  auto it = std::make_shared<Item>();
  it->kind = Item::Kind::Polyline;
  it->stroke = color;
  it->width = width_px;
  it->pts = pts;
  for (const auto& p : pts) include(p.x(), p.y());
  items_.push_back(it);
}

void Panel::segments(const std::vector<std::array<double, 4>>& segs, Color color, double width_px) {
  auto it = std::make_shared<Item>();
  it->kind = Item::Kind::Segments;
  it->stroke = color;
  it->width = width_px;
  it->segs = segs;
  for (const auto& s : segs) {
    include(s[0], s[1]);
    include(s[2], s[3]);
  }
  items_.push_back(it);
}

void Panel::points(const Points2& pts, Color color, double radius_px, bool filled) {
  auto it = std::make_shared<Item>();
  it->kind = Item::Kind::Points;
  (filled ? it->fill : it->stroke) = color;
  it->radius = radius_px;
  it->pts = pts;
  for (const auto& p : pts) include(p.x(), p.y());
  items_.push_back(it);
}

void Panel::circle(const Point2& center, double radius, Color fill, Color stroke, double width_px) {
  auto it = std::make_shared<Item>();
  it->kind = Item::Kind::Circle;
  it->fill = fill;
  it->stroke = stroke;
  it->width = width_px;
  it->radius = radius;
  it->pts = {center};
  include(center.x() - radius, center.y() - radius);
  include(center.x() + radius, center.y() + radius);
  items_.push_back(it);
}

void Panel::polygon(const Points2& pts, Color fill, Color stroke, double width_px) {
  auto it = std::make_shared<Item>();
  it->kind = Item::Kind::Polygon;
  it->fill = fill;
  it->stroke = stroke;
  it->width = width_px;
  it->pts = pts;
  for (const auto& p : pts) include(p.x(), p.y());
  items_.push_back(it);
}

void Panel::rect(double x0, double y0, double x1, double y1, Color fill, Color stroke,
                 double width_px) {
  polygon({Point2(x0, y0), Point2(x1, y0), Point2(x1, y1), Point2(x0, y1)}, fill, stroke, width_px);
}

void Panel::rotatedRect(const Point2& c, const Point2& size, double angle, Color fill, Color stroke,
                        double width_px) {
  const double ca = std::cos(angle), sa = std::sin(angle);
  Points2 pts;
  for (const auto& k : {Point2(-1, -1), Point2(1, -1), Point2(1, 1), Point2(-1, 1)}) {
    const double lx = 0.5 * size.x() * k.x(), ly = 0.5 * size.y() * k.y();
    pts.emplace_back(c.x() + ca * lx - sa * ly, c.y() + sa * lx + ca * ly);
  }
  polygon(pts, fill, stroke, width_px);
}

void Panel::text(double x, double y, const std::string& str, Color color, double size_px) {
  auto it = std::make_shared<Item>();
  it->kind = Item::Kind::Text;
  it->fill = color;
  it->size = size_px;
  it->text = str;
  it->pts = {Point2(x, y)};
  include(x, y);
  items_.push_back(it);
}

void Panel::legend(const std::string& label, Color color, Marker marker) {
  legend_.push_back({label, {color, marker}});
}

void Panel::boxPlot(const std::vector<std::string>& labels,
                    const std::vector<std::vector<double>>& samples,
                    const std::vector<Color>& colors) {
  if (labels.size() != samples.size()) {
    throw VizError("viz::Panel::boxPlot: " + std::to_string(labels.size()) + " labels for " +
                   std::to_string(samples.size()) + " sample sets");
  }
  if (!colors.empty() && colors.size() != samples.size()) {
    throw VizError("viz::Panel::boxPlot: colors must be empty or one per sample set");
  }
  categories_ = labels;
  include(-0.6, 0.0);
  include(static_cast<double>(labels.size()) - 0.4, 0.0);
  data_[2] = 1e300;  // the category padding must not pull the y range to 0
  data_[3] = -1e300;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (samples[i].empty()) continue;
    const BoxStats b = boxStats(samples[i]);
    const double x = static_cast<double>(i), hw = 0.3;
    const Color c = colors.empty() ? palette(static_cast<int>(i)) : colors[i];
    rect(x - hw, b.q1, x + hw, b.q3, c.withAlpha(0.35), c, 1.5);
    segments({{x - hw, b.median, x + hw, b.median}}, Color::black(), 2.0);
    segments({{x, b.q3, x, b.whisker_high},
              {x, b.q1, x, b.whisker_low},
              {x - hw / 2, b.whisker_high, x + hw / 2, b.whisker_high},
              {x - hw / 2, b.whisker_low, x + hw / 2, b.whisker_low}},
             c, 1.2);
    Points2 out;
    for (double v : b.outliers) out.emplace_back(x, v);
    if (!out.empty()) points(out, c, 2.5, false);
  }
}

void Panel::barChart(const std::vector<std::string>& labels, const std::vector<double>& values,
                     const std::vector<Color>& colors, const std::string& value_format) {
  if (labels.size() != values.size()) {
    throw VizError("viz::Panel::barChart: " + std::to_string(labels.size()) + " labels for " +
                   std::to_string(values.size()) + " values");
  }
  if (!colors.empty() && colors.size() != values.size()) {
    throw VizError("viz::Panel::barChart: colors must be empty or one per value");
  }
  categories_ = labels;
  include(-0.6, 0.0);
  include(static_cast<double>(labels.size()) - 0.4, 0.0);
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double x = static_cast<double>(i);
    const Color c = colors.empty() ? palette(static_cast<int>(i)) : colors[i];
    rect(x - 0.35, 0.0, x + 0.35, values[i], c, Color::black(), 0.8);
    if (!value_format.empty()) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), value_format.c_str(), values[i]);
      text(x, values[i], buf, Color::black(), 10.0);
      items_.back()->align = 0.5;
      include(x, values[i] * 1.08);  // room for the label
    }
  }
}

namespace {

void setColor(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

// "Nice" tick positions covering [lo, hi] (1, 2, 5 × 10^k steps).
std::vector<double> niceTicks(double lo, double hi, int target = 6) {
  std::vector<double> ticks;
  const double range = hi - lo;
  if (!(range > 0)) return ticks;
  const double raw = range / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) {
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  }
  return ticks;
}

void showText(cairo_t* cr, double x, double y, const std::string& s, double size, double align,
              double rotate = 0.0) {
  cairo_save(cr);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, rotate);
  cairo_move_to(cr, -align * ext.x_advance, 0);
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

void strokeFill(cairo_t* cr, const Color& fill, const Color& stroke, double width) {
  if (fill.visible()) {
    setColor(cr, fill);
    if (stroke.visible()) {
      cairo_fill_preserve(cr);
    } else {
      cairo_fill(cr);
    }
  }
  if (stroke.visible()) {
    setColor(cr, stroke);
    cairo_set_line_width(cr, width);
    cairo_stroke(cr);
  }
  cairo_new_path(cr);
}

}  // namespace

// One render's geometry: the panel and data rectangles in pixels, and the ticks (pixel, label).
struct Panel::Layout {
  double px0 = 0, py0 = 0, pw = 0, ph = 0;  // the panel
  double bx = 0, by = 0, bw = 0, bh = 0;    // the drawn data rectangle
  bool rotate_x = false;                    // slanted category labels
  std::vector<std::pair<double, std::string>> xt, yt;
};

Panel::Layout Panel::layout(void* context, int canvas_w, int canvas_h) {
  cairo_t* cr = static_cast<cairo_t*>(context);
  Layout L;
  L.px0 = fx_ * canvas_w;
  L.py0 = fy_ * canvas_h;
  L.pw = fw_ * canvas_w;
  L.ph = fh_ * canvas_h;
  const double ml = 62, mr = 14, mt = title_.empty() ? 10 : 26;
  double mb = xlabel_.empty() ? 28 : 44;
  // Long category labels are drawn slanted; make room for them below the axis.
  if (!categories_.empty()) {
    cairo_set_font_size(cr, 10);
    double total = 0, widest = 0;
    for (const auto& c : categories_) {
      cairo_text_extents_t ext;
      cairo_text_extents(cr, c.c_str(), &ext);
      total += ext.x_advance + 8;
      widest = std::max(widest, ext.x_advance);
    }
    L.rotate_x = total > L.pw - ml - mr;
    if (L.rotate_x) mb += 0.5 * widest * 0.9 - 6;
  }
  const double ax = L.px0 + ml, ay = L.py0 + mt;
  const double aw = std::max(10.0, L.pw - ml - mr), ah = std::max(10.0, L.ph - mt - mb);
  const std::array<double, 4> lim = axisLimits();
  const double x0 = lim[0], x1 = lim[1], y0 = lim[2], y1 = lim[3];
  sx_ = aw / (x1 - x0);
  sy_ = -ah / (y1 - y0);
  L.bx = ax;
  L.by = ay;
  L.bw = aw;
  L.bh = ah;
  if (equal_aspect_) {
    const double s = std::min(aw / (x1 - x0), ah / (y1 - y0));
    sx_ = s;
    sy_ = -s;
    L.bw = s * (x1 - x0);
    L.bh = s * (y1 - y0);
    L.bx = ax + 0.5 * (aw - L.bw);
    L.by = ay + 0.5 * (ah - L.bh);
  }
  ox_ = L.bx - sx_ * x0;
  oy_ = L.by + L.bh - sy_ * y0;
  if (axes_visible_) ticks(lim, &L);
  return L;
}

// Limits in (x, transformed y): explicit, else the drawn data with a margin, never empty.
std::array<double, 4> Panel::axisLimits() const {
  double x0, x1, y0, y1;
  if (has_limits_) {
    x0 = lim_[0];
    x1 = lim_[1];
    y0 = ty(lim_[2]);
    y1 = ty(lim_[3]);
  } else if (data_[0] <= data_[1]) {
    x0 = data_[0];
    x1 = data_[1];
    y0 = data_[2] <= data_[3] ? ty(data_[2]) : 0.0;
    y1 = data_[2] <= data_[3] ? ty(data_[3]) : 1.0;
    if (categories_.empty()) {
      const double mx = 0.04 * std::max(x1 - x0, 1e-9);
      x0 -= mx;
      x1 += mx;
    }
    const double my = 0.06 * std::max(y1 - y0, 1e-9);
    y0 -= my;
    y1 += my;
  } else {
    x0 = 0;
    x1 = 1;
    y0 = 0;
    y1 = 1;
  }
  if (!(x1 - x0 > 1e-12)) {
    x0 -= 0.5;
    x1 += 0.5;
  }
  if (!(y1 - y0 > 1e-12)) {
    const double d = log_y_ ? 0.5 : std::max(0.5, std::abs(y0) * 0.1);
    y0 -= d;
    y1 += d;
  }
  return {x0, x1, y0, y1};
}

// Tick positions in pixels with their labels: categories or nice numbers on x; nice numbers or
// decades (with 2x and 5x when fewer than two decades show) on a log y axis.
void Panel::ticks(const std::array<double, 4>& lim, Layout* L) const {
  const double x0 = lim[0], x1 = lim[1], y0 = lim[2], y1 = lim[3];
  auto X = [&](double x) { return sx_ * x + ox_; };
  auto Yt = [&](double t) { return sy_ * t + oy_; };  // already transformed
  if (!categories_.empty()) {
    for (std::size_t i = 0; i < categories_.size(); ++i) {
      L->xt.push_back({X(static_cast<double>(i)), categories_[i]});
    }
  } else {
    for (double t : niceTicks(x0, x1)) L->xt.push_back({X(t), common::formatNumber(t)});
  }
  if (log_y_) {
    const int k0 = static_cast<int>(std::ceil(y0 - 1e-9)), k1 = static_cast<int>(std::floor(y1));
    const bool dense = k1 - k0 < 2;
    for (int k = k0 - 1; k <= k1; ++k) {
      for (double m : dense ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
        const double t = k + std::log10(m);
        if (t >= y0 - 1e-9 && t <= y1 + 1e-9)
          L->yt.push_back({Yt(t), common::formatNumber(m * std::pow(10.0, k))});
      }
    }
  } else {
    for (double t : niceTicks(y0, y1)) L->yt.push_back({Yt(t), common::formatNumber(t)});
  }
}

void Panel::drawGrid(void* context, const Layout& L) const {
  cairo_t* cr = static_cast<cairo_t*>(context);
  if (!grid_ || !axes_visible_) return;
  setColor(cr, Color{0.9, 0.9, 0.9, 1});
  if (categories_.empty()) {
    for (const auto& t : L.xt) {
      cairo_move_to(cr, t.first, L.by);
      cairo_line_to(cr, t.first, L.by + L.bh);
    }
  }
  for (const auto& t : L.yt) {
    cairo_move_to(cr, L.bx, t.first);
    cairo_line_to(cr, L.bx + L.bw, t.first);
  }
  cairo_stroke(cr);
}

void Panel::drawItem(void* context, const Item& it) const {
  cairo_t* cr = static_cast<cairo_t*>(context);
  auto X = [&](double x) { return sx_ * x + ox_; };
  auto Y = [&](double y) { return sy_ * ty(y) + oy_; };
  cairo_new_path(cr);  // no stray segment from the previous item's current point
  switch (it.kind) {
    case Item::Kind::Polyline:
    case Item::Kind::Polygon:
      for (std::size_t i = 0; i < it.pts.size(); ++i) {
        const double x = X(it.pts[i].x()), y = Y(it.pts[i].y());
        if (i == 0) {
          cairo_move_to(cr, x, y);
        } else {
          cairo_line_to(cr, x, y);
        }
      }
      if (it.kind == Item::Kind::Polygon) {
        cairo_close_path(cr);
        strokeFill(cr, it.fill, it.stroke, it.width);
      } else {
        strokeFill(cr, Color::none(), it.stroke, it.width);
      }
      break;
    case Item::Kind::Segments:
      for (const auto& s : it.segs) {
        cairo_move_to(cr, X(s[0]), Y(s[1]));
        cairo_line_to(cr, X(s[2]), Y(s[3]));
      }
      strokeFill(cr, Color::none(), it.stroke, it.width);
      break;
    case Item::Kind::Points:
      for (const auto& p : it.pts) {
        cairo_new_sub_path(cr);
        cairo_arc(cr, X(p.x()), Y(p.y()), it.radius, 0, 2 * M_PI);
      }
      strokeFill(cr, it.fill, it.stroke, 1.0);
      break;
    case Item::Kind::Circle: {
      const Point2& c = it.pts[0];
      const double rx = std::abs(sx_) * it.radius;
      cairo_arc(cr, X(c.x()), Y(c.y()), rx, 0, 2 * M_PI);
      strokeFill(cr, it.fill, it.stroke, it.width);
      break;
    }
    case Item::Kind::Text:
      setColor(cr, it.fill);
      showText(cr, X(it.pts[0].x()), Y(it.pts[0].y()) - (it.align > 0 ? 3 : 0), it.text, it.size,
               it.align);
      break;
  }
}

// Items, clipped to the data rectangle.
void Panel::drawItems(void* context, const Layout& L) const {
  cairo_t* cr = static_cast<cairo_t*>(context);
  cairo_save(cr);
  cairo_rectangle(cr, L.bx, L.by, L.bw, L.bh);
  cairo_clip(cr);
  for (const auto& it : items_) drawItem(cr, *it);
  cairo_restore(cr);
}

// Frame, tick marks and labels, axis labels, title.
void Panel::drawAxes(void* context, const Layout& L) const {
  cairo_t* cr = static_cast<cairo_t*>(context);
  const double bx = L.bx, by = L.by, bw = L.bw, bh = L.bh;
  setColor(cr, Color::black());
  cairo_set_line_width(cr, 1.0);
  if (axes_visible_) {
    cairo_rectangle(cr, bx + 0.5, by + 0.5, bw - 1, bh - 1);
    cairo_stroke(cr);
  }
  const double tick_size = 10;
  for (const auto& t : L.xt) {
    if (t.first < bx - 0.5 || t.first > bx + bw + 0.5) continue;
    cairo_move_to(cr, t.first, by + bh);
    cairo_line_to(cr, t.first, by + bh + 4);
    cairo_stroke(cr);
    if (L.rotate_x) {
      showText(cr, t.first - 4, by + bh + 8, t.second, 9, 1.0, -M_PI / 6);
    } else {
      showText(cr, t.first, by + bh + 15, t.second, tick_size, 0.5);
    }
  }
  for (const auto& t : L.yt) {
    if (t.first < by - 0.5 || t.first > by + bh + 0.5) continue;
    cairo_move_to(cr, bx - 4, t.first);
    cairo_line_to(cr, bx, t.first);
    cairo_stroke(cr);
    showText(cr, bx - 6, t.first + 3.5, t.second, tick_size, 1.0);
  }
  if (!xlabel_.empty() && axes_visible_)
    showText(cr, bx + bw / 2, L.py0 + L.ph - 8, xlabel_, 11, 0.5);
  if (!ylabel_.empty() && axes_visible_)
    showText(cr, L.px0 + 14, by + bh / 2, ylabel_, 11, 0.5, -M_PI / 2);
  if (!title_.empty()) {
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    showText(cr, bx + bw / 2, L.py0 + 18, title_, 12, 0.5);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  }
}

// Legend, top-right inside the data rectangle.
void Panel::drawLegend(void* context, const Layout& L) const {
  cairo_t* cr = static_cast<cairo_t*>(context);
  if (legend_.empty()) return;
  cairo_set_font_size(cr, 10);
  double wmax = 0;
  for (const auto& e : legend_) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, e.first.c_str(), &ext);
    wmax = std::max(wmax, ext.x_advance);
  }
  const double lh = 14, lw = wmax + 30, lx = L.bx + L.bw - lw - 6, ly = L.by + 6;
  cairo_rectangle(cr, lx, ly, lw, lh * legend_.size() + 6);
  strokeFill(cr, Color{1, 1, 1, 0.85}, Color::gray(), 0.8);
  for (std::size_t i = 0; i < legend_.size(); ++i) {
    const Color& c = legend_[i].second.first;
    const double cy = ly + 3 + lh * (i + 0.5);
    switch (legend_[i].second.second) {
      case Marker::Circle:
        cairo_arc(cr, lx + 11, cy, 4, 0, 2 * M_PI);
        strokeFill(cr, c, Color::none(), 1);
        break;
      case Marker::Square:
        cairo_rectangle(cr, lx + 6, cy - 4.5, 10, 9);
        strokeFill(cr, c, Color::none(), 1);
        break;
      case Marker::Line:
        cairo_move_to(cr, lx + 4, cy);
        cairo_line_to(cr, lx + 18, cy);
        strokeFill(cr, Color::none(), c, 2);
        break;
    }
    setColor(cr, Color::black());
    showText(cr, lx + 22, cy + 3.5, legend_[i].first, 10, 0.0);
  }
}

void Panel::render(void* context, int canvas_w, int canvas_h) {
  cairo_t* cr = static_cast<cairo_t*>(context);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  const Layout L = layout(cr, canvas_w, canvas_h);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_width(cr, 1.0);
  drawGrid(cr, L);
  drawItems(cr, L);
  drawAxes(cr, L);
  drawLegend(cr, L);
}

// ------------------------------------------------------------------------------------------------

Canvas::Canvas(int width_px, int height_px, Color background)
    : width_(width_px), height_(height_px), background_(background) {
  if (width_px <= 0 || height_px <= 0 || width_px > 20000 || height_px > 20000) {
    throw VizError("viz::Canvas: size " + std::to_string(width_px) + "x" +
                   std::to_string(height_px) + " must be within 1..20000 px");
  }
}

Canvas::~Canvas() = default;

Panel& Canvas::addPanel(double x, double y, double w, double h) {
  if (!(w > 0) || !(h > 0) || x < 0 || y < 0 || x + w > 1.0 + 1e-9 || y + h > 1.0 + 1e-9) {
    throw VizError("viz::Canvas::addPanel: rectangle must lie within [0,1]x[0,1] with w, h > 0");
  }
  panels_.push_back(std::unique_ptr<Panel>(new Panel(x, y, w, h)));
  return *panels_.back();
}

std::vector<Panel*> Canvas::grid(int rows, int cols) {
  if (rows <= 0 || cols <= 0) throw VizError("viz::Canvas::grid: rows and cols must be > 0");
  std::vector<Panel*> out;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      out.push_back(&addPanel(static_cast<double>(c) / cols, static_cast<double>(r) / rows,
                              1.0 / cols, 1.0 / rows));
    }
  }
  return out;
}

void Canvas::save(const std::string& png_path) {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_, height_);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(surface);
    throw VizError(png_path + ": cannot allocate a " + std::to_string(width_) + "x" +
                   std::to_string(height_) + " image");
  }
  cairo_t* cr = cairo_create(surface);
  setColor(cr, background_);
  cairo_paint(cr);
  const double title_h = title_.empty() ? 0.0 : 26.0;
  if (!title_.empty()) {
    setColor(cr, Color::black());
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    showText(cr, width_ / 2.0, 18, title_, 14, 0.5);
  }
  for (auto& p : panels_) {
    cairo_save(cr);
    // Panels live below the canvas title: squeeze their vertical fractions.
    const double scale = (height_ - title_h) / height_;
    cairo_translate(cr, 0, title_h);
    Panel& panel = *p;
    const double fy = panel.fy_, fh = panel.fh_;
    panel.fy_ = fy * scale;
    panel.fh_ = fh * scale;
    panel.render(cr, width_, height_);
    panel.fy_ = fy;
    panel.fh_ = fh;
    panel.oy_ += title_h;  // toPixel reports canvas pixels
    cairo_restore(cr);
  }
  cairo_destroy(cr);
  const cairo_status_t st = cairo_surface_write_to_png(surface, png_path.c_str());
  cairo_surface_destroy(surface);
  if (st != CAIRO_STATUS_SUCCESS) {
    throw VizError(png_path + ": cannot write PNG (" + cairo_status_to_string(st) + ")");
  }
}

}  // namespace viz
}  // namespace humanoid_mldof
