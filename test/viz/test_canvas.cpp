#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include <cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "humanoid_mldof/viz/canvas.h"

using humanoid_mldof::viz::boxStats;
using humanoid_mldof::viz::Canvas;
using humanoid_mldof::viz::Color;
using humanoid_mldof::viz::Panel;
using humanoid_mldof::viz::Point2;
using humanoid_mldof::viz::quantile;
using humanoid_mldof::viz::VizError;

namespace {

std::string tmpPath(const std::string& name) {
  return "/tmp/test_canvas_" + std::to_string(getpid()) + "_" + name;
}

// A PNG read back with cairo; pixel() returns un-premultiplied 0xRRGGBB of opaque pixels.
struct Png {
  explicit Png(const std::string& path) : s(cairo_image_surface_create_from_png(path.c_str())) {}
  ~Png() { cairo_surface_destroy(s); }
  bool ok() const { return cairo_surface_status(s) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(s); }
  int height() const { return cairo_image_surface_get_height(s); }
  std::uint32_t pixel(int x, int y) const {
    cairo_surface_flush(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    return row[x] & 0xffffff;
  }
  cairo_surface_t* s;
};

bool near(std::uint32_t a, std::uint32_t b, int tol = 3) {
  for (int sh : {0, 8, 16}) {
    if (std::abs(static_cast<int>((a >> sh) & 0xff) - static_cast<int>((b >> sh) & 0xff)) > tol) {
      return false;
    }
  }
  return true;
}

}  // namespace

TEST(Canvas, WritesPngOfTheRequestedSizeWithDrawnColours) {
  Canvas canvas(400, 300);
  Panel& p = canvas.addPanel(0, 0, 1, 1);
  p.setLimits(0, 10, 0, 10);
  p.setTitle("test");
  p.setXLabel("x [m]");
  p.setYLabel("y [m]");
  p.rect(1, 1, 4, 4, Color::hex(0x00ff00));                                   // filled green
  p.rotatedRect(Point2(7, 7), Point2(2, 2), M_PI / 4, Color::hex(0x0000ff));  // blue diamond
  p.segments({{0, 8, 10, 8}}, Color::hex(0xff0000), 3.0);                     // red line at y = 8
  p.legend("green box", Color::hex(0x00ff00));
  const std::string path = tmpPath("basic.png");
  canvas.save(path);

  Png png(path);
  ASSERT_TRUE(png.ok()) << path;
  EXPECT_EQ(png.width(), 400);
  EXPECT_EQ(png.height(), 300);
  const Point2 green = p.toPixel(Point2(2.5, 2.5));
  EXPECT_TRUE(near(png.pixel(green.x(), green.y()), 0x00ff00))
      << std::hex << png.pixel(green.x(), green.y());
  // The diamond's centre is blue; its bounding box corner (inside the unrotated square) is not.
  const Point2 c = p.toPixel(Point2(7, 7));
  EXPECT_TRUE(near(png.pixel(c.x(), c.y()), 0x0000ff));
  const Point2 corner = p.toPixel(Point2(7.9, 6.1));
  EXPECT_FALSE(near(png.pixel(corner.x(), corner.y()), 0x0000ff));
  const Point2 red = p.toPixel(Point2(3, 8));
  EXPECT_TRUE(near(png.pixel(red.x(), red.y()), 0xff0000))
      << std::hex << png.pixel(red.x(), red.y());
  // Background stays white away from the primitives.
  const Point2 empty = p.toPixel(Point2(2.5, 6.5));
  EXPECT_TRUE(near(png.pixel(empty.x(), empty.y()), 0xffffff));
  std::remove(path.c_str());
}

TEST(Canvas, EqualAspectKeepsCirclesRoundAndDataMapsToPixelsConsistently) {
  Canvas canvas(600, 300);
  auto panels = canvas.grid(1, 2);
  ASSERT_EQ(panels.size(), 2u);
  Panel& p = *panels[1];
  p.setEqualAspect();
  p.setLimits(-1, 1, -1, 1);
  p.circle(Point2(0, 0), 0.5, Color::hex(0xff00ff));
  p.points({Point2(0.8, 0.8)}, Color::hex(0x00ffff), 4.0);
  const std::string path = tmpPath("aspect.png");
  canvas.save(path);
  const Point2 o = p.toPixel(Point2(0, 0)), ex = p.toPixel(Point2(1, 0)),
               ey = p.toPixel(Point2(0, 1));
  EXPECT_NEAR(ex.x() - o.x(), o.y() - ey.y(), 1e-9);  // same scale, y up
  EXPECT_GT(o.x(), 300);                              // second panel is the right half
  Png png(path);
  ASSERT_TRUE(png.ok());
  const Point2 in_x = p.toPixel(Point2(0.4, 0)), in_y = p.toPixel(Point2(0, -0.4));
  EXPECT_TRUE(near(png.pixel(in_x.x(), in_x.y()), 0xff00ff));
  EXPECT_TRUE(near(png.pixel(in_y.x(), in_y.y()), 0xff00ff));
  const Point2 out = p.toPixel(Point2(0.45, 0.45));  // outside radius 0.5 (0.636 from centre)
  EXPECT_FALSE(near(png.pixel(out.x(), out.y()), 0xff00ff));
  const Point2 dot = p.toPixel(Point2(0.8, 0.8));
  EXPECT_TRUE(near(png.pixel(dot.x(), dot.y()), 0x00ffff));
  std::remove(path.c_str());
}

TEST(Canvas, BoxPlotAndBarsDrawWhereTheStatisticsAre) {
  Canvas canvas(500, 400);
  auto panels = canvas.grid(2, 1);
  Panel& box = *panels[0];
  box.boxPlot({"a", "b"}, {{1, 2, 3, 4, 5, 6, 7, 8, 9}, {}},
              {Color::hex(0xff0000), Color::hex(0x0000ff)});
  Panel& bars = *panels[1];
  bars.barChart({"a", "b"}, {100, 50}, {Color::hex(0x00ff00), Color::hex(0x0000ff)}, "%.0f%%");
  bars.setLimits(-0.6, 1.4, 0, 110);
  const std::string path = tmpPath("box.png");
  canvas.save(path);
  Png png(path);
  ASSERT_TRUE(png.ok());
  // Median line (black) at y = 5 on box 0; box interior (q1=3..q3=7) is tinted red.
  const Point2 med = box.toPixel(Point2(0.15, 5));
  EXPECT_LT(png.pixel(med.x(), med.y()) & 0xff, 0x40u);
  const Point2 inside = box.toPixel(Point2(0.15, 4));
  const std::uint32_t v = png.pixel(inside.x(), inside.y());
  EXPECT_GT((v >> 16) & 0xff, 0xf0u);
  EXPECT_LT(v & 0xff, 0xc0u);
  const Point2 bar_b_top = bars.toPixel(Point2(1, 45)), above_b = bars.toPixel(Point2(1.2, 75));
  EXPECT_TRUE(near(png.pixel(bar_b_top.x(), bar_b_top.y()), 0x0000ff));
  EXPECT_TRUE(near(png.pixel(above_b.x(), above_b.y()), 0xffffff));
  std::remove(path.c_str());
}

TEST(Canvas, LogAxisMapsDecadesEvenly) {
  Canvas canvas(300, 300);
  Panel& p = canvas.addPanel(0, 0, 1, 1);
  p.setLogY();
  p.setLimits(0, 1, 1e-3, 1e1);
  p.points({Point2(0.5, 0.5)}, Color::red());  // limits below the data must not be clamped
  const std::string path = tmpPath("log.png");
  canvas.save(path);
  const double a = p.toPixel(Point2(0, 1e-3)).y(), b = p.toPixel(Point2(0, 1e-2)).y(),
               c = p.toPixel(Point2(0, 1e-1)).y();
  EXPECT_NEAR(a - b, b - c, 1e-6);
  EXPECT_GT(a, b);
  const double d = p.toPixel(Point2(0, 1e1)).y();
  EXPECT_NEAR(a - d, 4 * (a - b), 1e-6);
  std::remove(path.c_str());
}

TEST(BoxStats, QuartilesWhiskersOutliers) {
  const auto b = boxStats({5, 1, 2, 3, 4, 100});
  EXPECT_DOUBLE_EQ(b.median, 3.5);
  EXPECT_DOUBLE_EQ(b.q1, 2.25);  // numpy.percentile(.., 25) of [1 2 3 4 5 100]
  EXPECT_DOUBLE_EQ(b.q3, 4.75);
  EXPECT_DOUBLE_EQ(b.whisker_low, 1);
  EXPECT_DOUBLE_EQ(b.whisker_high, 5);
  ASSERT_EQ(b.outliers.size(), 1u);
  EXPECT_DOUBLE_EQ(b.outliers[0], 100);
  EXPECT_DOUBLE_EQ(quantile({7}, 0.9), 7);
  EXPECT_THROW(boxStats({}), VizError);
}

TEST(Canvas, BadInputNamesTheProblem) {
  Canvas canvas(50, 50);
  canvas.addPanel(0, 0, 1, 1).rect(0, 0, 1, 1, Color::red());
  const std::string bad = "/nonexistent_dir_for_test/x.png";
  try {
    canvas.save(bad);
    FAIL() << "expected VizError";
  } catch (const VizError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  EXPECT_THROW(Canvas(0, 10), VizError);
  EXPECT_THROW(canvas.addPanel(0.5, 0, 0.6, 1), VizError);
  Panel& p = canvas.addPanel(0, 0, 1, 1);
  EXPECT_THROW(p.setLimits(1, 0, 0, 1), VizError);
  EXPECT_THROW(p.boxPlot({"a"}, {{1}, {2}}), VizError);
  EXPECT_THROW(p.barChart({"a", "b"}, {1}), VizError);
}
