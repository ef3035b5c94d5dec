#include "plot/figure.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <libxml/parser.h>
#include <libxml/tree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "png_reader.h"

namespace skyshield::plot {
namespace {

using ::testing::HasSubstr;
using testing::PngImage;
using testing::Rgb8;
using testing::ToRgb8;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kTol = 2;  // cairo quantises a colour through 16 bits; allow a couple of levels

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "skyshield_plot_" + name; }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void ExpectColor(const Rgb8& actual, const Rgb8& expected, const std::string& where) {
  EXPECT_NEAR(actual.r, expected.r, kTol) << where;
  EXPECT_NEAR(actual.g, expected.g, kTol) << where;
  EXPECT_NEAR(actual.b, expected.b, kTol) << where;
}

/// The pixel is clearly not colour `c` (background, grid line or anything else).
void ExpectNotColor(const Rgb8& actual, const Rgb8& c, const std::string& where) {
  const int distance = std::abs(actual.r - c.r) + std::abs(actual.g - c.g) + std::abs(actual.b - c.b);
  EXPECT_GT(distance, 60) << where << ": got " << actual.r << "," << actual.g << "," << actual.b;
}

Rgb8 Rgb8Of(const Color& c) { return ToRgb8(c.r, c.g, c.b); }

/// A 4 × 3 heat map with two empty cells, written to PNG, read back with cairo: the pixel at each cell centre
/// has the cell's Viridis colour, and empty cells have the empty colour.
TEST(FigureRendering, HeatmapCellsHaveViridisColoursAndEmptyColour) {
  Figure fig(640, 480);
  Axes& ax = fig.At(0, 0);
  HeatGrid g = HeatGrid::Empty(-1.0, 2.0, 0.5, 1.0, 4, 3);
  const double vmin = 10, vmax = 20;
  for (int iy = 0; iy < 3; ++iy) {
    for (int ix = 0; ix < 4; ++ix) g.at(ix, iy) = vmin + (vmax - vmin) * (iy * 4 + ix) / 11.0;
  }
  g.at(1, 2) = kNaN;
  g.at(3, 0) = kNaN;
  const Color empty = Rgb(200, 30, 30);
  ax.Heatmap(g, vmin, vmax, empty, "value");
  ax.SetEqualAspect(true);
  const std::string path = TempPath("heatmap.png");
  fig.WritePng(path);
  const PngImage img = PngImage::FromFile(path);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 640);
  EXPECT_EQ(img.height(), 480);
  const DataToPixel t = fig.PanelTransform(0, 0);
  for (int iy = 0; iy < 3; ++iy) {
    for (int ix = 0; ix < 4; ++ix) {
      const double x = g.x0 + (ix + 0.5) * g.cell_w, y = g.y0 + (iy + 0.5) * g.cell_h;
      const double v = g.at(ix, iy);
      const Rgb8 expected = std::isnan(v) ? Rgb8Of(empty) : Rgb8Of(Viridis((v - vmin) / (vmax - vmin)));
      ExpectColor(img.AtPoint(t.X(x), t.Y(y)), expected, "cell " + std::to_string(ix) + "," + std::to_string(iy));
    }
  }
  // Cell (0, 0) holds vmin: Viridis(0) = #440154; the last cell holds vmax: #fde725.
  ExpectColor(img.AtPoint(t.X(-0.75), t.Y(2.5)), Rgb8{0x44, 0x01, 0x54}, "vmin cell");
  ExpectColor(img.AtPoint(t.X(0.75), t.Y(4.5)), Rgb8{0xfd, 0xe7, 0x25}, "vmax cell");
}

TEST(FigureRendering, ColourBarRightOfPanelRunsFromVminToVmax) {
  Figure fig(600, 400);
  Axes& ax = fig.At(0, 0);
  HeatGrid g = HeatGrid::Empty(0, 0, 1, 1, 2, 1);
  g.values = {0.0, 1.0};
  ax.Heatmap(g, 0, 1, Color{1, 1, 1, 1}, "probability");
  const PngImage img = PngImage::FromBytes(fig.EncodePng());
  ASSERT_TRUE(img.ok());
  const PixelRect a = fig.PanelTransform(0, 0).area();
  // The bar starts kColorbarGap (14 px) right of the plot area and is 16 px wide.
  const double bar_x = a.right() + 14 + 8;
  // Row at fraction f of the bar's height from the bottom shows Viridis(f) (±1 slice of the 256).
  for (double f : {0.02, 0.25, 0.5, 0.75, 0.98}) {
    const Rgb8 p = img.AtPoint(bar_x, a.bottom() - f * a.height);
    const Rgb8 lo = Rgb8Of(Viridis(f - 1.5 / 256)), hi = Rgb8Of(Viridis(f + 1.5 / 256));
    for (auto [v, l, h] : {std::tuple{p.r, lo.r, hi.r}, std::tuple{p.g, lo.g, hi.g}, std::tuple{p.b, lo.b, hi.b}}) {
      EXPECT_GE(v, std::min(l, h) - kTol) << "fraction " << f;
      EXPECT_LE(v, std::max(l, h) + kTol) << "fraction " << f;
    }
  }
  // Outside the bar's ends: not viridis's extremes (the bar spans exactly the plot area's height).
  ExpectNotColor(img.AtPoint(bar_x, a.y - 4), Rgb8Of(Viridis(1.0)), "above the bar");
  ExpectNotColor(img.AtPoint(bar_x, a.bottom() + 4), Rgb8Of(Viridis(0.0)), "below the bar");
}

TEST(FigureRendering, FilledRectangleInteriorAndClippingToPlotArea) {
  Figure fig(500, 400);
  Axes& ax = fig.At(0, 0);
  ax.SetXRange(0, 10);
  ax.SetYRange(0, 10);
  const Color fill = Rgb(10, 200, 120);
  ax.Rectangle(2, 3, 6, 5, FillStyle{fill}, std::nullopt);
  const Color big = Rgb(250, 100, 0);
  ax.Rectangle(8, -50, 50, 50, FillStyle{big}, std::nullopt);  // reaches far outside the axes
  const PngImage img = PngImage::FromBytes(fig.EncodePng());
  ASSERT_TRUE(img.ok());
  const DataToPixel t = fig.PanelTransform(0, 0);
  ExpectColor(img.AtPoint(t.X(4), t.Y(4)), Rgb8Of(fill), "rectangle interior");
  ExpectColor(img.AtPoint(t.X(2.2), t.Y(4.8)), Rgb8Of(fill), "near corner (2, 5)");
  ExpectNotColor(img.AtPoint(t.X(1), t.Y(4)), Rgb8Of(fill), "left of rectangle");
  ExpectNotColor(img.AtPoint(t.X(4), t.Y(6)), Rgb8Of(fill), "above rectangle (y up)");
  ExpectColor(img.AtPoint(t.X(9), t.Y(9)), Rgb8Of(big), "clipped rectangle inside");
  const PixelRect& a = t.area();
  // Nothing of the big rectangle outside the plot area: not right of it, not above, not below.
  EXPECT_EQ(img.CountNear(Rgb8Of(big), 10, static_cast<int>(a.right()) + 1, 0, img.width(), img.height()), 0);
  EXPECT_EQ(img.CountNear(Rgb8Of(big), 10, 0, 0, img.width(), static_cast<int>(a.y) - 1), 0);
  EXPECT_EQ(img.CountNear(Rgb8Of(big), 10, 0, static_cast<int>(a.bottom()) + 1, img.width(), img.height()), 0);
}

TEST(FigureRendering, HighYLandsNearTheTop) {
  Figure fig(400, 400);
  Axes& ax = fig.At(0, 0);
  ax.SetXRange(0, 1);
  ax.SetYRange(0, 1);
  const Color red = Rgb(220, 0, 0);
  const Color blue = Rgb(0, 0, 220);
  ax.Markers({0.5}, {0.9}, MarkerStyle{red, MarkerShape::kSquare, 10});
  ax.Markers({0.5}, {0.1}, MarkerStyle{blue, MarkerShape::kSquare, 10});
  const PngImage img = PngImage::FromBytes(fig.EncodePng());
  ASSERT_TRUE(img.ok());
  const PixelRect a = fig.PanelTransform(0, 0).area();
  const int mid = static_cast<int>(a.y + 0.5 * a.height);
  EXPECT_GT(img.CountNear(Rgb8Of(red), 3, 0, 0, img.width(), static_cast<int>(a.y + 0.2 * a.height)), 50);
  EXPECT_EQ(img.CountNear(Rgb8Of(red), 3, 0, mid, img.width(), img.height()), 0);
  EXPECT_GT(img.CountNear(Rgb8Of(blue), 3, 0, static_cast<int>(a.y + 0.8 * a.height), img.width(), img.height()), 50);
  EXPECT_EQ(img.CountNear(Rgb8Of(blue), 3, 0, 0, img.width(), mid), 0);
}

TEST(FigureRendering, LineBreaksAtNaN) {
  Figure fig(500, 300);
  Axes& ax = fig.At(0, 0);
  ax.SetXRange(0, 10);
  ax.SetYRange(0, 2);
  const Color c = Rgb(0, 120, 0);
  ax.Line({0, 4, kNaN, 6, 10}, {1, 1, 1, 1, 1}, LineStyle{c, 3.0, {}});
  const PngImage img = PngImage::FromBytes(fig.EncodePng());
  const DataToPixel t = fig.PanelTransform(0, 0);
  ExpectColor(img.AtPoint(t.X(2), t.Y(1)), Rgb8Of(c), "first piece");
  ExpectColor(img.AtPoint(t.X(8), t.Y(1)), Rgb8Of(c), "second piece");
  ExpectNotColor(img.AtPoint(t.X(5), t.Y(1)), Rgb8Of(c), "gap at NaN");
}

TEST(FigureRendering, StepHoldsValueUntilNextSample) {
  Figure fig(500, 300);
  Axes& ax = fig.At(0, 0);
  ax.SetXRange(0, 3);
  ax.SetYRange(0, 3);
  const Color c = Rgb(120, 0, 120);
  ax.Step({0, 1, 2}, {1, 2, 1}, LineStyle{c, 3.0, {}});
  const PngImage img = PngImage::FromBytes(fig.EncodePng());
  const DataToPixel t = fig.PanelTransform(0, 0);
  ExpectColor(img.AtPoint(t.X(0.5), t.Y(1)), Rgb8Of(c), "y0 held on [0, 1)");
  ExpectColor(img.AtPoint(t.X(1.5), t.Y(2)), Rgb8Of(c), "y1 held on [1, 2)");
  ExpectNotColor(img.AtPoint(t.X(0.5), t.Y(2)), Rgb8Of(c), "no pre-step");
  ExpectColor(img.AtPoint(t.X(1), t.Y(1.5)), Rgb8Of(c), "vertical jump at x = 1");
}

TEST(FigureRendering, BandFillsBetweenLowerAndUpper) {
  Figure fig(500, 300);
  Axes& ax = fig.At(0, 0);
  ax.SetXRange(0, 4);
  ax.SetYRange(0, 4);
  const Color c = Rgb(30, 60, 200);
  ax.Band({0, 1, 2, 3, 4}, {1, 1, 1, 1, 1}, {2, 2, 2, 3, 3}, FillStyle{c});
  const PngImage img = PngImage::FromBytes(fig.EncodePng());
  const DataToPixel t = fig.PanelTransform(0, 0);
  ExpectColor(img.AtPoint(t.X(0.5), t.Y(1.5)), Rgb8Of(c), "inside");
  ExpectNotColor(img.AtPoint(t.X(0.5), t.Y(2.5)), Rgb8Of(c), "above upper");
  ExpectColor(img.AtPoint(t.X(3.5), t.Y(2.5)), Rgb8Of(c), "inside where upper = 3");
  ExpectNotColor(img.AtPoint(t.X(0.5), t.Y(0.5)), Rgb8Of(c), "below lower");
}

TEST(FigureRendering, BandBreaksAtNonFiniteBound) {
  Figure fig(500, 300);
  Axes& ax = fig.At(0, 0);
  ax.SetXRange(0, 4);
  ax.SetYRange(0, 4);
  const Color c = Rgb(200, 60, 30);
  ax.Band({0, 1, 1.8, 2, 2.2, 3, 4}, {1, 1, 1, kNaN, 1, 1, 1}, {3, 3, 3, 3, 3, 3, 3}, FillStyle{c});
  const PngImage img = PngImage::FromBytes(fig.EncodePng());
  const DataToPixel t = fig.PanelTransform(0, 0);
  ExpectColor(img.AtPoint(t.X(0.7), t.Y(2.3)), Rgb8Of(c), "first piece");
  ExpectColor(img.AtPoint(t.X(3.3), t.Y(2.3)), Rgb8Of(c), "second piece");
  ExpectNotColor(img.AtPoint(t.X(2.0), t.Y(2.3)), Rgb8Of(c), "gap where lower is NaN");
}

TEST(FigureRendering, LegendShowsLabelledItemsTopRight) {
  const Color c = Rgb(0, 170, 0);
  auto render = [&](bool legend) {
    Figure fig(500, 300);
    Axes& ax = fig.At(0, 0);
    ax.SetXRange(0, 1);
    ax.SetYRange(0, 1);
    ax.Line({0, 1}, {0.05, 0.05}, LineStyle{c, 3.0, {}}, "signal");
    ax.SetLegend(legend);
    const PixelRect a = fig.PanelTransform(0, 0).area();
    const PngImage img = PngImage::FromBytes(fig.EncodePng());
    // Green pixels in the top-right quarter of the plot area (the line itself is at the bottom).
    return img.CountNear(Rgb8Of(c), 10, static_cast<int>(a.x + 0.5 * a.width), static_cast<int>(a.y),
                         static_cast<int>(a.right()), static_cast<int>(a.y + 0.5 * a.height));
  };
  EXPECT_EQ(render(false), 0);
  EXPECT_GT(render(true), 20);
}

TEST(FigureRendering, PanelsTileTheFigureBelowTheTitle) {
  Figure fig(800, 600, 2, 2);
  fig.SetTitle("Title");
  const PixelRect a00 = fig.PanelTransform(0, 0).area();
  const PixelRect a01 = fig.PanelTransform(0, 1).area();
  const PixelRect a10 = fig.PanelTransform(1, 0).area();
  EXPECT_GT(a00.y, 20.0);  // below the figure title
  EXPECT_LT(a00.right(), 400.0);
  EXPECT_GT(a01.x, 400.0);
  EXPECT_LT(a00.bottom(), a10.y);
  EXPECT_GT(a10.y, 300.0);
}

TEST(FigureRendering, EmptyAndDegenerateAxesRender) {
  Figure fig(600, 400, 1, 3);
  fig.At(0, 1).Markers({2}, {3}, MarkerStyle{});              // a single point
  fig.At(0, 2).Line({0, 1, 2}, {5, 5, 5}, LineStyle{});       // all y equal
  fig.At(0, 2).Line({kNaN, kNaN}, {kNaN, 1}, LineStyle{});    // nothing finite
  const PngImage img = PngImage::FromBytes(fig.EncodePng());
  ASSERT_TRUE(img.ok());
  const DataToPixel t = fig.PanelTransform(0, 2);
  EXPECT_LT(t.y_range().min, 5.0);
  EXPECT_GT(t.y_range().max, 5.0);
  EXPECT_FALSE(fig.EncodeSvg().empty());
}

/// 50,000-point lines (a long time series) render, and a 1600 × 900 figure with several noisy series stays small.
TEST(FigureRendering, LargeLinesRenderToAReasonablePng) {
  Figure fig(1600, 900, 2, 1);
  for (int s = 0; s < 4; ++s) {
    std::vector<double> x(50000), y(50000);
    unsigned state = 12345u + s;
    for (int i = 0; i < 50000; ++i) {
      state = state * 1664525u + 1013904223u;
      x[i] = i * 0.01;
      y[i] = std::sin(i * 0.001 * (s + 1)) + 0.05 * (static_cast<double>(state >> 8) / (1u << 24) - 0.5);
    }
    fig.At(s / 2, 0).Line(x, y, LineStyle{Palette(s), 1.0, {}}, "series " + std::to_string(s));
    fig.At(s / 2, 0).SetLegend(true);
  }
  const std::string path = TempPath("large.png");
  fig.WritePng(path);
  const std::string bytes = ReadFile(path);
  EXPECT_GT(bytes.size(), 1000u);
  EXPECT_LT(bytes.size(), 3u * 1024u * 1024u);
  const PngImage img = PngImage::FromFile(path);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 1600);
}

TEST(FigureRendering, SameCallsGiveIdenticalPngBytes) {
  auto make = [] {
    Figure fig(400, 300);
    fig.SetTitle("Determinism");
    Axes& ax = fig.At(0, 0);
    ax.SetTitle("panel");
    ax.SetXLabel("time [s]");
    ax.SetYLabel("value");
    ax.Line({0, 1, 2, 3}, {0, 1, 0.5, 2}, LineStyle{Palette(0), 1.5, {4, 2}}, "a");
    ax.Markers({0.5, 2.5}, {1, 1}, MarkerStyle{Palette(1), MarkerShape::kCross, 6}, "b");
    ax.Text(1, 1.5, "note", Color{});
    ax.SetLegend(true);
    return fig;
  };
  const std::string path = TempPath("determinism.png");
  make().WritePng(path);
  const std::string a = ReadFile(path);
  const std::string b = make().EncodePng();
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
  EXPECT_EQ(make().EncodePng(), b);
}

/// The SVG parses as XML (libxml2) with root <svg> and the figure's size in px.
TEST(FigureRendering, SvgIsWellFormedWithFigureSize) {
  Figure fig(720, 405);
  fig.SetTitle("SVG");
  fig.At(0, 0).Line({0, 1}, {0, 1}, LineStyle{}, "line");
  fig.At(0, 0).Heatmap(HeatGrid::Empty(0, 0, 0.5, 0.5, 2, 2), 0, 1, Color{0.9, 0.9, 0.9, 1}, "v");
  const std::string path = TempPath("figure.svg");
  fig.WriteSvg(path);
  xmlDocPtr doc = xmlReadFile(path.c_str(), nullptr, XML_PARSE_NONET);
  ASSERT_NE(doc, nullptr);
  xmlNodePtr root = xmlDocGetRootElement(doc);
  ASSERT_NE(root, nullptr);
  EXPECT_STREQ(reinterpret_cast<const char*>(root->name), "svg");
  auto attribute = [&](const char* name) {
    xmlChar* v = xmlGetProp(root, reinterpret_cast<const xmlChar*>(name));
    std::string s = v == nullptr ? "" : reinterpret_cast<const char*>(v);
    xmlFree(v);
    return s;
  };
  EXPECT_EQ(attribute("width"), "720px");
  EXPECT_EQ(attribute("height"), "405px");
  EXPECT_EQ(attribute("viewBox"), "0 0 720 405");
  xmlFreeDoc(doc);
  EXPECT_EQ(ReadFile(path).substr(0, 5), "<?xml");
}

/// SVG is byte-identical for the same calls too, also when other surfaces were made in between (cairo's
/// surface counter moves on), and WriteSvg writes exactly EncodeSvg.
TEST(FigureRendering, SameCallsGiveIdenticalSvgBytes) {
  auto make = [] {
    Figure fig(300, 200);
    fig.SetTitle("t");
    fig.At(0, 0).Line({0, 1}, {0, 1}, LineStyle{}, "a");
    fig.At(0, 0).SetLegend(true);
    fig.At(0, 0).Heatmap(HeatGrid::Empty(0, 0, 1, 1, 2, 2), 0, 1, Color{}, "v");
    return fig;
  };
  const std::string a = make().EncodeSvg();
  make().EncodePng();  // makes more cairo surfaces
  const std::string b = make().EncodeSvg();
  EXPECT_EQ(a, b);
  EXPECT_NE(a.find("<g id=\"surface1\">"), std::string::npos);
  const std::string path = TempPath("same.svg");
  make().WriteSvg(path);
  EXPECT_EQ(ReadFile(path), a);
}

TEST(Figure, ConstructorThrowsOnBadSize) {
  EXPECT_THROW(Figure(0, 100), std::invalid_argument);
  EXPECT_THROW(Figure(100, -1), std::invalid_argument);
  EXPECT_THROW(Figure(20001, 100), std::invalid_argument);
}

TEST(Figure, ConstructorThrowsOnBadGrid) {
  EXPECT_THROW(Figure(100, 100, 0, 1), std::invalid_argument);
  EXPECT_THROW(Figure(100, 100, 1, 101), std::invalid_argument);
}

TEST(Figure, AtThrowsOutOfRange) {
  Figure fig(100, 100, 2, 3);
  EXPECT_NO_THROW(fig.At(1, 2));
  EXPECT_THROW(fig.At(2, 0), std::out_of_range);
  EXPECT_THROW(fig.At(0, -1), std::out_of_range);
  EXPECT_THROW(fig.PanelTransform(0, 3), std::out_of_range);
}

TEST(Figure, WritePngThrowsOnUnwritablePathWithPathAndStatus) {
  Figure fig(100, 100);
  const std::string path = "/nonexistent-skyshield-dir/sub/figure.png";
  EXPECT_THROW(fig.WritePng(path), std::runtime_error);
  try {
    fig.WritePng(path);
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("error"));
  }
}

TEST(Figure, WriteSvgThrowsOnUnwritablePath) {
  Figure fig(100, 100);
  const std::string path = "/nonexistent-skyshield-dir/sub/figure.svg";
  EXPECT_THROW(fig.WriteSvg(path), std::runtime_error);
  try {
    fig.WriteSvg(path);
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
}

}  // namespace
}  // namespace skyshield::plot
