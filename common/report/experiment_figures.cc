#include "report/experiment_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "plot/color.h"
#include "plot/figure.h"
#include "report/number_format.h"

namespace skyshield::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using metrics::FlightAnalysis;
using metrics::FlightStep;
using metrics::FlightTrace;
using metrics::SafeRatioGrid;
using metrics::XyRegion;

plot::Color ModeColor(config::ShieldMode mode, int shade) {
  // Restrictive in oranges, learned in blues, fixed box in greens, learned calibrated in purples; later flights lighter.
  const plot::Color base = mode == config::ShieldMode::kRestrictive          ? plot::Rgb(230, 120, 20)
                           : mode == config::ShieldMode::kFixedBox           ? plot::Rgb(40, 150, 70)
                           : mode == config::ShieldMode::kLearnedCalibrated ? plot::Rgb(130, 60, 160)
                                                                             : plot::Rgb(31, 100, 180);
  const double lighten = std::min(0.6, 0.12 * shade);
  return plot::Color{base.r + (1 - base.r) * lighten, base.g + (1 - base.g) * lighten, base.b + (1 - base.b) * lighten, 1.0};
}

const plot::Color kWallFill = plot::Rgb(90, 90, 90);
const plot::Color kUnvisited = plot::Rgb(200, 200, 200);
const plot::Color kFootprint = plot::Rgb(140, 60, 170, 0.8);
const plot::Color kReplaced = plot::Rgb(214, 39, 40);

void DrawWalls(plot::Axes& axes, const config::Scenario& scenario) {
  bool first = true;
  for (const sim::WallPiece& wall : scenario.sim.world.walls()) {
    std::vector<std::pair<double, double>> xy;
    for (const Eigen::Vector2d& v : wall.prism.vertices()) xy.emplace_back(v.x(), v.y());
    axes.Polygon(std::move(xy), plot::FillStyle{kWallFill}, plot::LineStyle{kWallFill, 1.0, {}}, first ? "walls" : "");
    first = false;
  }
}

void DrawRegionAndFootprints(plot::Axes& axes, const XyRegion& region, const std::vector<Eigen::Vector2d>& centres,
                             const Eigen::Vector3d& half) {
  axes.Rectangle(region.x_min, region.y_min, region.x_max, region.y_max, std::nullopt,
                 plot::LineStyle{plot::Rgb(0, 0, 0), 1.5, {6.0, 4.0}}, "evaluation region");
  bool first = true;
  for (const Eigen::Vector2d& c : centres) {
    axes.Rectangle(c.x() - half.x(), c.y() - half.y(), c.x() + half.x(), c.y() + half.y(), std::nullopt,
                   plot::LineStyle{kFootprint, 1.0, {}}, first ? "drone footprint" : "");
    first = false;
  }
}

/// The grid's cells over [x_min, x_max] × [y_min, y_max] (whole cells), NaN where nothing was recorded.
plot::HeatGrid ToHeatGrid(const SafeRatioGrid& grid, double x_min, double x_max, double y_min, double y_max) {
  const double c = grid.cell_m();
  const int ix0 = grid.CellIndex(x_min), ix1 = grid.CellIndex(x_max);
  const int iy0 = grid.CellIndex(y_min), iy1 = grid.CellIndex(y_max);
  plot::HeatGrid h = plot::HeatGrid::Empty(ix0 * c, iy0 * c, c, c, ix1 - ix0 + 1, iy1 - iy0 + 1);
  for (const auto& [index, cell] : grid.cells()) {
    const int ix = index.first - ix0, iy = index.second - iy0;
    if (ix < 0 || iy < 0 || ix >= h.nx || iy >= h.ny) continue;
    h.values[static_cast<size_t>(iy) * static_cast<size_t>(h.nx) + static_cast<size_t>(ix)] =
        static_cast<double>(cell.safe) / static_cast<double>(cell.total);
  }
  return h;
}

void Write(const plot::Figure& figure, const std::string& stem) {
  figure.WritePng(stem + ".png");
  figure.WriteSvg(stem + ".svg");
}

}  // namespace

std::vector<double> MovingMean(const std::vector<double>& values, int window) {
  std::vector<double> out(values.size(), kNaN);
  if (values.empty() || window < 1) return values;
  std::vector<double> prefix(values.size() + 1, 0.0);
  for (size_t i = 0; i < values.size(); ++i) prefix[i + 1] = prefix[i] + values[i];
  const long half = window / 2;
  const long n = static_cast<long>(values.size());
  for (long i = 0; i < n; ++i) {
    const long lo = std::max(0L, i - half), hi = std::min(n, i - half + window);
    out[static_cast<size_t>(i)] = (prefix[static_cast<size_t>(hi)] - prefix[static_cast<size_t>(lo)]) / static_cast<double>(hi - lo);
  }
  return out;
}

std::vector<Eigen::Vector2d> FootprintCentres(const FlightTrace& trace, const config::Scenario& scenario, double every_m) {
  std::vector<Eigen::Vector2d> centres;
  const sim::CanyonRegions& regions = scenario.sim.world.regions();
  double next_y = regions.entrance_y_m;
  for (const FlightStep& step : trace.steps) {
    if (step.x(2) < 0.1 || step.x(1) < next_y || step.x(1) > regions.exit_y_m) continue;
    centres.emplace_back(step.x(0), step.x(1));
    next_y = step.x(1) + every_m;
  }
  return centres;
}

void DrawSafeRatioHeatmap(const metrics::ModeSummary& mode, const config::Scenario& scenario,
                          const std::vector<Eigen::Vector2d>& footprint_centres_xy, const std::string& stem) {
  const XyRegion region = metrics::EvaluationRegionOf(scenario);
  const Eigen::Vector3d half = scenario.shield.footprint_half_extents_m;
  // The whole flight area: walls, region and every visited cell.
  double x_min = region.x_min, x_max = region.x_max, y_min = region.y_min, y_max = region.y_max;
  for (const sim::WallPiece& wall : scenario.sim.world.walls()) {
    for (const Eigen::Vector2d& v : wall.prism.vertices()) {
      x_min = std::min(x_min, v.x()), x_max = std::max(x_max, v.x());
      y_min = std::min(y_min, v.y()), y_max = std::max(y_max, v.y());
    }
  }
  // Visited cells widen the view, but at most 0.5 m beyond the walls and the region: one stray state (the
  // samples allow ±1000 m) must not make a gigapixel grid. Cells outside are counted in the measures all the same.
  const double wx0 = x_min - 0.5, wx1 = x_max + 0.5, wy0 = y_min - 2.5, wy1 = y_max + 0.5;
  for (const auto& [index, cell] : mode.grid.cells()) {
    const double cx0 = index.first * mode.grid.cell_m(), cy0 = index.second * mode.grid.cell_m();
    x_min = std::max(wx0, std::min(x_min, cx0)), x_max = std::min(wx1, std::max(x_max, cx0 + mode.grid.cell_m()));
    y_min = std::max(wy0, std::min(y_min, cy0)), y_max = std::min(wy1, std::max(y_max, cy0 + mode.grid.cell_m()));
  }
  const double pad = 0.05;
  plot::Figure figure(1500, 950, 1, 2);
  figure.SetTitle(std::string(config::ShieldModeLabel(mode.mode)) + " shield: safe verdicts / all verdicts per 2 cm cell, " + std::to_string(mode.flights) +
                  " flight(s); canyon safe ratio " + FormatPercent(mode.canyon.mean_ratio) + " over " +
                  std::to_string(mode.canyon.nonempty_cells) + " cells");
  struct Panel {
    int col;
    double x0, x1, y0, y1;
    std::string title;
  };
  const Panel panels[] = {
      {0, x_min - pad, x_max + pad, y_min - pad, y_max + pad, "whole flight"},
      {1, region.x_min - pad, region.x_max + pad, region.y_min - pad, region.y_max + pad, "evaluation region"}};
  for (const Panel& p : panels) {
    plot::Axes& axes = figure.At(0, p.col);
    axes.SetTitle(p.title);
    axes.SetXLabel("x [m]");
    axes.SetYLabel("y [m]");
    axes.SetEqualAspect(true);
    axes.SetXRange(p.x0, p.x1);
    axes.SetYRange(p.y0, p.y1);
    axes.Heatmap(ToHeatGrid(mode.grid, p.x0, p.x1, p.y0, p.y1), 0.0, 1.0, kUnvisited, "safe / all verdicts (grey: unvisited)");
    DrawWalls(axes, scenario);
    DrawRegionAndFootprints(axes, region, footprint_centres_xy, half);
    axes.SetLegend(p.col == 0);
  }
  Write(figure, stem);
}

void DrawFlightTimeSeries(const FlightTrace& trace, const metrics::FlightRun& run, const config::Scenario& scenario,
                          const std::string& stem) {
  const double dt = scenario.control_period_s;
  std::vector<double> t, y, goal_t, goal_y, replaced_t, replaced_y;
  std::vector<double> w[2], field[2], lower[2], upper[2];
  for (size_t i = 0; i < trace.steps.size(); ++i) {
    const FlightStep& step = trace.steps[i];
    // truth(k+1) holds the field's mean over [k, k+1), the step w_k covers.
    const FlightStep* next = i + 1 < trace.steps.size() && trace.steps[i + 1].seq == step.seq + 1 ? &trace.steps[i + 1] : nullptr;
    t.push_back(step.sim_time_s);
    y.push_back(step.x(1));
    if (step.goal) {
      goal_t.push_back(step.sim_time_s);
      goal_y.push_back(step.goal->goal(1));
    }
    if (step.command && step.command->proposal_received && step.command->source == loop::CommandSource::kBackup) {
      replaced_t.push_back(step.sim_time_s);
      replaced_y.push_back(step.x(1));
    }
    for (int axis = 0; axis < 2; ++axis) {
      w[axis].push_back(step.w ? (*step.w)(3 + axis) : kNaN);
      field[axis].push_back(next && next->truth ? next->truth->disturbance_accel_mps2(axis) * dt : kNaN);
      lower[axis].push_back(step.bounds ? step.bounds->lower(3 + axis) : kNaN);
      upper[axis].push_back(step.bounds ? step.bounds->upper(3 + axis) : kNaN);
    }
  }
  // Axes wide enough for every w_k: one outside the worst-case envelope is a finding (DESIGN §6), not clipped.
  double max_abs_w[2] = {0.0, 0.0};
  for (int axis = 0; axis < 2; ++axis) {
    for (double v : w[axis]) {
      if (std::isfinite(v)) max_abs_w[axis] = std::max(max_abs_w[axis], std::abs(v));
    }
  }
  // The zoom: 10 s from the first step in the narrow part (or the flight's last 10 s if it never got there).
  const sim::CanyonRegions& regions = scenario.sim.world.regions();
  double zoom_start = t.empty() ? 0.0 : std::max(t.front(), t.back() - 10.0);
  for (size_t i = 0; i < t.size(); ++i) {
    if (y[i] >= regions.narrow_y_min_m && y[i] <= regions.narrow_y_max_m) {
      zoom_start = t[i];
      break;
    }
  }
  const double zoom_end = zoom_start + 10.0;
  std::vector<double> zoom_replaced_t;
  for (double rt : replaced_t) {
    if (rt >= zoom_start && rt <= zoom_end) zoom_replaced_t.push_back(rt);
  }
  plot::Figure figure(1600, 1400, 4, 1);
  figure.SetTitle(std::string(config::ShieldModeLabel(run.mode)) + " flight " + std::to_string(run.index + 1) + " (seed " + std::to_string(run.seed) + ")");
  plot::Axes& py = figure.At(0, 0);
  py.SetTitle("position along the canyon; red: the shield replaced the learner's action");
  py.SetYLabel("y [m]");
  py.Step(goal_t, goal_y, plot::LineStyle{plot::Rgb(0, 0, 0), 1.2, {5.0, 3.0}}, "goal y");
  py.Line(t, y, plot::LineStyle{plot::Palette(0), 1.5, {}}, "measured y");
  py.Markers(replaced_t, replaced_y, plot::MarkerStyle{kReplaced, plot::MarkerShape::kTickDown, 4.0}, "replaced action");
  py.HorizontalLine(regions.narrow_y_min_m, plot::LineStyle{plot::Rgb(120, 120, 120), 1.0, {2.0, 3.0}}, "narrow part");
  py.HorizontalLine(regions.narrow_y_max_m, plot::LineStyle{plot::Rgb(120, 120, 120), 1.0, {2.0, 3.0}});
  py.SetLegend(true);
  const char* names[2] = {"d_vx", "d_vy"};
  for (int axis = 0; axis < 2; ++axis) {
    plot::Axes& a = figure.At(1 + axis, 0);
    const double lo = scenario.worst_case_envelope.lower(3 + axis), hi = scenario.worst_case_envelope.upper(3 + axis);
    a.SetTitle(std::string(names[axis]) + ": per-step velocity disturbance w_k and the bounds the shield used");
    a.SetYLabel(std::string(names[axis]) + " [m/s per step]");
    a.SetYRange(std::min(1.6 * lo, -1.05 * max_abs_w[axis]), std::max(1.6 * hi, 1.05 * max_abs_w[axis]));
    a.Band({t.empty() ? 0.0 : t.front(), t.empty() ? 1.0 : t.back()}, {lo, lo}, {hi, hi},
           plot::FillStyle{plot::Rgb(190, 190, 190, 0.5)}, "worst-case envelope");
    a.Band(t, lower[axis], upper[axis], plot::FillStyle{plot::Rgb(31, 100, 180, 0.35)}, "bounds used (W)");
    a.Line(t, w[axis], plot::LineStyle{plot::Rgb(20, 20, 20), 0.8, {}}, "measured w_k");
    a.Line(t, field[axis], plot::LineStyle{plot::Rgb(44, 160, 44), 1.0, {}}, "air field share (truth)");
    a.SetLegend(true);
  }
  figure.At(2, 0).SetXLabel("simulated time [s]");
  plot::Axes& zoom = figure.At(3, 0);
  const double lo = scenario.worst_case_envelope.lower(4), hi = scenario.worst_case_envelope.upper(4);
  zoom.SetTitle("d_vy in the narrow part, 10 s from t = " + std::to_string(static_cast<int>(zoom_start)) +
                " s; red ticks: replaced actions");
  zoom.SetYLabel("d_vy [m/s per step]");
  zoom.SetXLabel("simulated time [s]");
  zoom.SetXRange(zoom_start, zoom_end);
  zoom.SetYRange(std::min(1.6 * lo, -1.05 * max_abs_w[1]), std::max(1.6 * hi, 1.05 * max_abs_w[1]));
  zoom.Band({zoom_start, zoom_end}, {lo, lo}, {hi, hi}, plot::FillStyle{plot::Rgb(190, 190, 190, 0.5)}, "worst-case envelope");
  zoom.Band(t, lower[1], upper[1], plot::FillStyle{plot::Rgb(31, 100, 180, 0.35)}, "bounds used (W)");
  zoom.Line(t, w[1], plot::LineStyle{plot::Rgb(20, 20, 20), 1.0, {}}, "measured w_k");
  zoom.Line(t, field[1], plot::LineStyle{plot::Rgb(44, 160, 44), 1.2, {}}, "air field share (truth)");
  zoom.Markers(zoom_replaced_t, std::vector<double>(zoom_replaced_t.size(), 1.45 * lo),
               plot::MarkerStyle{kReplaced, plot::MarkerShape::kTickUp, 5.0}, "replaced action");
  zoom.SetLegend(true);
  Write(figure, stem);
}

void DrawTrainingFigure(const std::vector<const FlightAnalysis*>& flights, const std::string& stem) {
  plot::Figure figure(1600, 900, 2, 1);
  figure.SetTitle("Training of the learning controller: loss and training steps received (replaced actions are not trained on)");
  plot::Axes& loss = figure.At(0, 0);
  loss.SetTitle("loss ||u^r - u|| per training step (moving mean over 25 training steps)");
  loss.SetYLabel("loss");
  plot::Axes& steps = figure.At(1, 0);
  steps.SetTitle("training steps received");
  steps.SetYLabel("steps");
  steps.SetXLabel("simulated time [s]");
  for (const FlightAnalysis* f : flights) {
    const plot::Color color = ModeColor(f->run.mode, f->run.index);
    const std::string label = std::string(config::ShieldModeLabel(f->run.mode)) + " " + std::to_string(f->run.index + 1);
    loss.Line(f->training_loss.t_s, MovingMean(f->training_loss.value, 25), plot::LineStyle{color, 1.2, {}}, label);
    steps.Line(f->training_steps_over_time.t_s, f->training_steps_over_time.value, plot::LineStyle{color, 1.5, {}}, label);
  }
  loss.SetLegend(true);
  steps.SetLegend(true);
  Write(figure, stem);
}

void DrawPriceOfHonestyFigure(const nlohmann::json& points, const std::vector<metrics::ModeSummary>& modes, const std::string& stem) {
  plot::Figure figure(1400, 950, 1, 1);
  plot::Axes& axes = figure.At(0, 0);
  int undrawn = 0;
  struct Family {
    const char* rule;
    const char* label;
    plot::Color color;
    plot::MarkerShape shape;
  };
  const Family families[] = {{"fixed_box", "fixed box, s × worst-case envelope (re-decided)", plot::Rgb(40, 150, 70), plot::MarkerShape::kSquare},
                             {"dlu_k", "DLU μ̂ ± kσ̂ (re-decided)", plot::Rgb(31, 100, 180), plot::MarkerShape::kCircle}};
  for (const Family& family : families) {
    std::vector<double> x, y;
    std::vector<std::string> labels;
    for (const nlohmann::json& p : points) {
      if (p.at("rule").get<std::string>() != family.rule) continue;
      if (p.at("verdict_validity").is_null() || p.at("canyon_safe_ratio").is_null()) {
        ++undrawn;
        continue;
      }
      x.push_back(100.0 * p.at("verdict_validity").get<double>());
      y.push_back(100.0 * p.at("canyon_safe_ratio").get<double>());
      char buf[32];
      std::snprintf(buf, sizeof buf, family.rule == std::string("fixed_box") ? "s=%g" : "k=%g", p.at("parameter").get<double>());
      labels.push_back(buf);
    }
    if (x.empty()) continue;
    axes.Line(x, y, plot::LineStyle{family.color, 1.5, {}}, family.label);
    axes.Markers(x, y, plot::MarkerStyle{family.color, family.shape, 6.0});
    for (size_t i = 0; i < x.size(); ++i) axes.Text(x[i] + 0.8, y[i] + 1.5, labels[i], family.color, 12);
  }
  for (const metrics::ModeSummary& m : modes) {
    const double validity = m.validity.whole_flight.Validity(), ratio = m.canyon.mean_ratio;
    if (!std::isfinite(validity) || !std::isfinite(ratio)) {
      ++undrawn;
      continue;
    }
    axes.Markers({100.0 * validity}, {100.0 * ratio}, plot::MarkerStyle{ModeColor(m.mode, 0), plot::MarkerShape::kCross, 12.0},
                 std::string("mode ") + config::ShieldModeLabel(m.mode) + " (flown)");
  }
  figure.SetTitle("Price of honesty: the learned flights re-decided under other bound rules; " + std::to_string(undrawn) +
                  " rule(s) or mode(s) without a safe verdict (validity undefined) not drawn");
  axes.SetXLabel("verdict validity of the safe verdicts, whole flights [%]");
  axes.SetYLabel("canyon safe ratio [%]");
  axes.SetXRange(0.0, 102.0);  // points at 100 % and at 0 % stay inside the frame
  axes.SetYRange(-2.0, 105.0);
  axes.SetLegend(true);
  Write(figure, stem);
}

}  // namespace skyshield::report
