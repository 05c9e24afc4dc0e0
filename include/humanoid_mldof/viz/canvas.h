// A small cairo-based plotting canvas: one PNG, one or more panels (subplots), each mapping data
// coordinates to pixels with axes, ticks, labels and a title. Used by `plan --png` (trees like the
// paper's Fig. 9), `walk --png` and `bench` (box plots, success-rate bars).
//
// Panels are retained-mode: primitives are recorded in data coordinates and rendered by
// Canvas::save(), so a panel's axis limits can be computed from everything drawn into it (or set
// explicitly with setLimits). Sizes given in "px" are device pixels; everything else is data units.
//
// Plain C++17 and cairo only (no ROS). Errors throw VizError naming the path or the argument.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace humanoid_mldof {
namespace viz {

class VizError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// RGBA colour, each channel in [0, 1].
struct Color {
  double r = 0.0, g = 0.0, b = 0.0, a = 1.0;
  /// From 0xRRGGBB, with alpha in [0, 1].
  static Color hex(std::uint32_t rgb, double alpha = 1.0);
  Color withAlpha(double alpha) const { return Color{r, g, b, alpha}; }
  static Color black() { return {0, 0, 0, 1}; }
  static Color white() { return {1, 1, 1, 1}; }
  static Color gray() { return {0.5, 0.5, 0.5, 1}; }
  static Color red() { return hex(0xd62728); }
  static Color green() { return hex(0x2ca02c); }
  static Color blue() { return hex(0x1f77b4); }
  static Color orange() { return hex(0xff7f0e); }
  static Color none() { return {0, 0, 0, 0}; }  // "don't fill" / "don't stroke"
  bool visible() const { return a > 0.0; }
};

/// The i-th colour of a 10-colour qualitative palette (matplotlib's tab10), cycling.
Color palette(int i);

/// Box-plot statistics of a sample: median, quartiles (linear interpolation between order
/// statistics, like numpy's default), whiskers at the most extreme samples within 1.5 IQR of the
/// box, and the samples beyond them (outliers). Throws VizError for an empty sample.
struct BoxStats {
  double median = 0, q1 = 0, q3 = 0, whisker_low = 0, whisker_high = 0;
  std::vector<double> outliers;
};
BoxStats boxStats(std::vector<double> samples);
/// Quantile p in [0, 1] of a sample (linear interpolation). Throws VizError if empty.
double quantile(std::vector<double> samples, double p);

enum class Marker { Circle, Square, Line };

using Point2 = Eigen::Vector2d;
using Points2 = std::vector<Point2, Eigen::aligned_allocator<Point2>>;

/// One subplot. Obtain from Canvas::addPanel / Canvas::grid; owned by the canvas.
class Panel {
 public:
  // --- axes -----------------------------------------------------------------------------------
  void setTitle(const std::string& title) { title_ = title; }
  void setXLabel(const std::string& label) { xlabel_ = label; }
  void setYLabel(const std::string& label) { ylabel_ = label; }
  /// Fixed data limits; without it the limits enclose everything drawn (plus a 4 % margin).
  void setLimits(double x_min, double x_max, double y_min, double y_max);
  /// Same scale on both axes (maps, top/side views): the data rectangle is centred in the panel.
  void setEqualAspect(bool equal = true) { equal_aspect_ = equal; }
  /// Logarithmic y axis (base 10); values <= 0 are clamped to the smallest positive one drawn.
  void setLogY(bool log_y = true) { log_y_ = log_y; }
  /// Categorical x axis: tick label i at x = i (box plots and bar charts set this themselves).
  void setXCategories(const std::vector<std::string>& labels) { categories_ = labels; }
  void setGrid(bool grid = true) { grid_ = grid; }
  /// Hide the frame, ticks, grid and axis labels (e.g. a panel that only holds a legend).
  void setAxesVisible(bool visible) { axes_visible_ = visible; }

  // --- primitives (data coordinates) ------------------------------------------------------------
  void polyline(const Points2& pts, Color color, double width_px = 1.5);
  /// Many independent segments (a tree's edges): each entry is {x0, y0, x1, y1}. Drawn as one path.
  void segments(const std::vector<std::array<double, 4>>& segs, Color color, double width_px = 1.0);
  /// Dots of a fixed pixel radius at each point.
  void points(const Points2& pts, Color color, double radius_px = 2.0, bool filled = true);
  /// Circle of a data-unit radius (equal aspect recommended).
  void circle(const Point2& center, double radius, Color fill, Color stroke = Color::none(),
              double width_px = 1.0);
  /// Axis-aligned rectangle between two corners.
  void rect(double x0, double y0, double x1, double y1, Color fill, Color stroke = Color::none(),
            double width_px = 1.0);
  /// Rectangle of `size` centred at `center`, rotated by `angle` [rad] counter-clockwise.
  void rotatedRect(const Point2& center, const Point2& size, double angle, Color fill,
                   Color stroke = Color::none(), double width_px = 1.0);
  void polygon(const Points2& pts, Color fill, Color stroke = Color::none(), double width_px = 1.0);
  /// Text with its left baseline at (x, y); size in px.
  void text(double x, double y, const std::string& str, Color color = Color::black(),
            double size_px = 11.0);
  /// An entry in the panel's legend box (top-right).
  void legend(const std::string& label, Color color, Marker marker = Marker::Square);

  // --- statistical plots (categorical x axis) -------------------------------------------------
  /// One box per sample set at x = 0, 1, ...; labels become the x categories. Empty sample sets
  /// are skipped (nothing drawn at that category). colors may be empty (palette) or one per set.
  void boxPlot(const std::vector<std::string>& labels,
               const std::vector<std::vector<double>>& samples,
               const std::vector<Color>& colors = {});
  /// One bar per value from 0 up to the value; the value is printed above the bar with
  /// `value_format` (printf style, e.g. "%.0f%%"; empty: no text).
  void barChart(const std::vector<std::string>& labels, const std::vector<double>& values,
                const std::vector<Color>& colors = {}, const std::string& value_format = "");

  /// Pixel position of a data point after layout (valid once the canvas has been rendered, e.g.
  /// after save()); used by tests to find what was drawn.
  Point2 toPixel(const Point2& data) const;

 private:
  friend class Canvas;
  struct Item;
  Panel(double x, double y, double w, double h);
  void include(double x, double y);
  // Rendering, in its sections (cairo_t* passed as void*: cairo stays out of this header).
  struct Layout;
  void render(void* cairo_context, int canvas_w, int canvas_h);
  Layout layout(void* cairo_context, int canvas_w, int canvas_h);  // sets the pixel mapping
  std::array<double, 4> axisLimits() const;
  void ticks(const std::array<double, 4>& limits, Layout* layout) const;
  void drawGrid(void* cairo_context, const Layout& layout) const;
  void drawItem(void* cairo_context, const Item& item) const;
  void drawItems(void* cairo_context, const Layout& layout) const;
  void drawAxes(void* cairo_context, const Layout& layout) const;
  void drawLegend(void* cairo_context, const Layout& layout) const;
  double ty(double y) const;  // log transform if enabled

  double fx_, fy_, fw_, fh_;  // panel rectangle as fractions of the canvas
  std::string title_, xlabel_, ylabel_;
  std::vector<std::string> categories_;
  bool has_limits_ = false, equal_aspect_ = false, log_y_ = false, grid_ = true;
  bool axes_visible_ = true;
  double lim_[4] = {0, 1, 0, 1};                     // x_min, x_max, y_min, y_max (explicit)
  double data_[4] = {1e300, -1e300, 1e300, -1e300};  // bounding box of what was drawn
  double min_positive_y_ = 1e300;
  std::vector<std::shared_ptr<Item>> items_;
  std::vector<std::pair<std::string, std::pair<Color, Marker>>> legend_;
  // Layout after render: pixel = (sx * x + ox, sy * ty(y) + oy).
  double sx_ = 1, ox_ = 0, sy_ = -1, oy_ = 0;
};

/// A W×H PNG with panels.
class Canvas {
 public:
  Canvas(int width_px, int height_px, Color background = Color::white());
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }
  /// A panel covering the rectangle (x, y, w, h) given as fractions of the canvas (y down).
  Panel& addPanel(double x, double y, double w, double h);
  /// rows × cols equal panels, returned row-major.
  std::vector<Panel*> grid(int rows, int cols);
  /// A title across the top of the canvas (panels are shifted down to make room).
  void setTitle(const std::string& title) { title_ = title; }

  /// Renders every panel and writes the PNG. Throws VizError naming the path if it cannot be
  /// written (missing directory, no permission).
  void save(const std::string& png_path);

 private:
  int width_, height_;
  Color background_;
  std::string title_;
  std::vector<std::unique_ptr<Panel>> panels_;
};

}  // namespace viz
}  // namespace humanoid_mldof
