#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "config/scenario.h"
#include "metrics/flight_analysis.h"
#include "metrics/flight_trace.h"
#include "metrics/mode_summary.h"

// The experiment's figures (DESIGN §7), each written as <stem>.png and <stem>.svg with common/plot (cairo).

namespace skyshield::report {

/// Paper Figs. 4–5: the 2 cm grid of one mode's verdicts coloured by safe / all (unvisited cells grey), the
/// walls, the evaluation region outlined, and the drone's footprint (the box the shield inflates its reachable
/// sets by) at `footprint_centres_xy`. Two panels: the whole flight area and the evaluation region.
/// @throws std::runtime_error if a file cannot be written.
void DrawSafeRatioHeatmap(const metrics::ModeSummary& mode, const config::Scenario& scenario,
                          const std::vector<Eigen::Vector2d>& footprint_centres_xy, const std::string& stem);

/// Paper Fig. 3 for one flight: y with the goal's steps and the replaced actions marked; the measured d_vx and
/// d_vy (w_k's velocity components, what the bounds must cover) with the bounds the shield used, the worst-case
/// envelope as a band and the air field's share (truth, a_field · dt); and d_vy over a 10 s window in the narrow
/// part of the canyon, where the paper's figure zooms in.
/// @throws std::runtime_error if a file cannot be written.
void DrawFlightTimeSeries(const metrics::FlightTrace& trace, const metrics::FlightRun& run, const config::Scenario& scenario,
                          const std::string& stem);

/// Training per mode: the policy's loss ‖u^r − u‖ per training step (moving mean over 25) and the training steps it received, over
/// simulated time, one line per flight.
/// @throws std::runtime_error if a file cannot be written.
void DrawTrainingFigure(const std::vector<const metrics::FlightAnalysis*>& flights, const std::string& stem);

/// The price of honesty: canyon safe ratio against verdict validity, one line per rule family (fixed box s ×
/// envelope, DLU μ̂ ± kσ̂) through `points` (summary.json "price_of_honesty", PriceOfHonestyToJson), each point
/// labelled with its parameter, and each mode's own measured point (ModeSummary: canyon safe ratio, whole-flight
/// verdict validity) marked. Points without a safe verdict (validity undefined) are not drawn; the title says how many.
/// @throws std::runtime_error if a file cannot be written.
void DrawPriceOfHonestyFigure(const nlohmann::json& points, const std::vector<metrics::ModeSummary>& modes, const std::string& stem);

/// Footprint centres for the heatmap: the measured xy of `trace` each time it has advanced `every_m` further in y
/// while airborne between the canyon's entrance and exit.
std::vector<Eigen::Vector2d> FootprintCentres(const metrics::FlightTrace& trace, const config::Scenario& scenario, double every_m);

/// Moving mean over `window` samples (centred; shorter at the ends).
std::vector<double> MovingMean(const std::vector<double>& values, int window);

}  // namespace skyshield::report
