#include "report/experiment_page.h"

#include <algorithm>
#include <optional>
#include <sstream>
#include <vector>

#include "config/scenario.h"
#include "report/experiment_manifest.h"
#include "report/number_format.h"

namespace skyshield::report {

namespace {

void Figure(std::ostream& html, const std::string& stem, const std::string& caption) {
  const std::string s = HtmlEscape(stem);
  html << "<figure><a href=\"" << s << ".svg\"><img src=\"" << s << ".png\" alt=\"" << HtmlEscape(caption)
       << "\"/></a><figcaption>" << HtmlEscape(caption) << " (<a href=\"" << s << ".svg\">SVG</a>)</figcaption></figure>\n";
}

}  // namespace

std::string HtmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

/// The mode's label (config::ShieldModeLabel) for a name of summary.json; the name itself if it is no mode.
std::string Label(const std::string& mode) {
  const std::optional<config::ShieldMode> parsed = config::ParseShieldMode(mode);
  return parsed ? config::ShieldModeLabel(*parsed) : mode;
}

/// The modes of summary.json in report order (restrictive, fixed_box, learned, learned_calibrated), not the JSON object's alphabetical one;
/// modes the experiment does not know follow.
std::vector<std::string> ReportOrder(const nlohmann::json& modes) {
  std::vector<std::string> order;
  for (const config::ShieldMode mode : ExperimentModes()) {
    if (modes.contains(config::ShieldModeName(mode))) order.push_back(config::ShieldModeName(mode));
  }
  for (const auto& [mode, m] : modes.items()) {
    if (std::find(order.begin(), order.end(), mode) == order.end()) order.push_back(mode);
  }
  return order;
}

/// Title, style and the run's provenance.
void WriteHead(std::ostream& html, const nlohmann::json& summary) {
  const std::string scenario = HtmlEscape(summary.at("scenario").get<std::string>());
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
       << "<title>Skyshield experiment: " << scenario << "</title>\n"
       << "<style>\nbody{font-family:sans-serif;margin:2em;max-width:1700px;color:#222}\n"
       << "table{border-collapse:collapse;margin:1em 0}th,td{border:1px solid #bbb;padding:4px 10px;text-align:right}\n"
       << "th{background:#eee}td:first-child,th:first-child{text-align:left}\n"
       << "img{max-width:100%;border:1px solid #ddd}figure{margin:1.5em 0}\n</style>\n</head>\n<body>\n";
  html << "<h1>Skyshield canyon experiment: " << scenario << "</h1>\n";
  html << "<p>Started " << HtmlEscape(summary.at("created_utc").get<std::string>()) << ", through the "
       << HtmlEscape(summary.at("stack").get<std::string>()) << " services, "
       << HtmlEscape(summary.at("timing").get<std::string>()) << " timing. Scenario file: <a href=\""
       << HtmlEscape(summary.at("scenario_file").get<std::string>()) << "\">"
       << HtmlEscape(summary.at("scenario_file").get<std::string>()) << "</a>; numbers: <a href=\"summary.json\">summary.json</a>.</p>\n";
}

/// The paper's figures are for its canyon (deploy/scenarios/canyon.textproto, scenario name "canyon"): the
/// page compares with them only for that scenario.
bool IsThePapersCanyon(const nlohmann::json& summary) { return summary.at("scenario").get<std::string>() == "canyon"; }

/// The per-mode table, next to the paper's figures for the paper's canyon, and the learned-over-restrictive
/// ratio; a note says why a value is n/a.
void WriteModeTable(std::ostream& html, const nlohmann::json& summary, const std::vector<std::string>& order) {
  const nlohmann::json& modes = summary.at("modes");
  const nlohmann::json& paper = summary.at("comparison").at("paper_canyon_safe_ratio");
  const bool papers_canyon = IsThePapersCanyon(summary);
  html << "<h2>Summary per mode</h2>\n<table>\n<tr><th>measure</th>";
  for (const std::string& mode : order) html << "<th>" << HtmlEscape(Label(mode)) << "</th>";
  html << "</tr>\n";
  const auto row = [&](const std::string& name, auto cell) {
    html << "<tr><td>" << name << "</td>";
    for (const std::string& mode : order) html << "<td>" << cell(mode, modes.at(mode)) << "</td>";
    html << "</tr>\n";
  };
  row("bounds (the learned modes' bound rule)", [](const std::string& mode, const nlohmann::json& m) {
    if (!m.at("bound_rule").is_null()) return HtmlEscape(m.at("bound_rule").get<std::string>());
    return mode == config::ShieldModeName(config::ShieldMode::kFixedBox) ? std::string("fixed box (scenario fixed_box)")
                                                                          : std::string("worst case");
  });
  row("canyon safe ratio (mean over non-empty 2 cm cells of the evaluation region)",
      [](const std::string&, const nlohmann::json& m) { return FormatPercent(m.at("canyon_safe_ratio")); });
  if (papers_canyon) {
    row("paper, same measure (real Crazyflie)", [&](const std::string& mode, const nlohmann::json&) {
      return paper.contains(mode) ? FormatPercent(paper.at(mode)) : std::string("n/a");
    });
  }
  row("non-empty cells in the region", [](const std::string&, const nlohmann::json& m) {
    return std::to_string(m.at("canyon").at("nonempty_cells").get<long long>());
  });
  row("safe share, whole flights", [](const std::string&, const nlohmann::json& m) { return FormatPercent(m.at("safe_share")); });
  row("flights completed / flown", [](const std::string&, const nlohmann::json& m) {
    return std::to_string(m.at("completed").get<int>()) + " / " + std::to_string(m.at("flights").get<int>());
  });
  row("collisions", [](const std::string&, const nlohmann::json& m) { return std::to_string(m.at("collisions").get<int>()); });
  row("training steps received", [](const std::string&, const nlohmann::json& m) {
    return std::to_string(m.at("training_steps").get<long long>());
  });
  row("training steps skipped (action replaced)", [](const std::string&, const nlohmann::json& m) {
    return std::to_string(m.at("skipped_training_steps").get<long long>());
  });
  row("bounds coverage of measured w_k", [](const std::string&, const nlohmann::json& m) { return FormatPercent(m.at("coverage")); });
  // DESIGN §3: the proof of a safe verdict at k assumes all of w_k … w_{k+N−1} in the box it used.
  const auto validity = [](const char* region) {
    return [region](const std::string&, const nlohmann::json& m) {
      const nlohmann::json& v = m.at("verdict_validity_detail").at(region);
      return FormatPercent(v.at("validity")) + " of " + std::to_string(v.at("valid").get<long long>() + v.at("invalid").get<long long>());
    };
  };
  row("verdict validity: safe verdicts whose next N measured w_k all lay in their box, whole flight", validity("whole_flight"));
  row("verdict validity, open space", validity("open_space"));
  row("verdict validity, narrow part", validity("narrow_part"));
  row("validity of every learned box (the calibrated rule's target), whole flight", [](const std::string&, const nlohmann::json& m) {
    const nlohmann::json& v = m.at("learned_box_validity").at("whole_flight");
    return FormatPercent(v.at("validity")) + " of " + std::to_string(v.at("valid").get<long long>() + v.at("invalid").get<long long>());
  });
  row("safe verdicts undecidable (window not fully observed)", [](const std::string&, const nlohmann::json& m) {
    return std::to_string(m.at("verdict_validity_detail").at("whole_flight").at("undecidable").get<long long>());
  });
  row("per-value miss rate (measured / implied by validity)", [](const std::string&, const nlohmann::json& m) {
    const nlohmann::json& v = m.at("verdict_validity_detail").at("whole_flight");
    return FormatNumber(v.at("per_value_miss_rate"), "%.2e") + " / " + FormatNumber(v.at("implied_per_value_miss_rate"), "%.2e");
  });
  row("tracking error RMS", [](const std::string&, const nlohmann::json& m) { return FormatNumber(m.at("tracking_error_m"), "%.1f cm", 100.0); });
  row("smallest wall clearance", [](const std::string&, const nlohmann::json& m) { return FormatNumber(m.at("min_clearance_m"), "%.1f cm", 100.0); });
  row("verify time p50 / p99", [](const std::string&, const nlohmann::json& m) {
    return FormatNumber(m.at("verify_time_us_p50"), "%.1f") + " / " + FormatNumber(m.at("verify_time_us_p99"), "%.1f") + " µs";
  });
  row("loop latency p50 / p99", [](const std::string&, const nlohmann::json& m) {
    return FormatNumber(m.at("loop_latency_ms_p50"), "%.2f") + " / " + FormatNumber(m.at("loop_latency_ms_p99"), "%.2f") + " ms";
  });
  const nlohmann::json& ratio = summary.at("comparison").at("learned_over_restrictive");
  html << "</table>\n<p>Learned over restrictive canyon safe ratio: " << FormatNumber(ratio, "%.2f×");
  if (papers_canyon) {
    html << " (paper: " << FormatNumber(summary.at("comparison").at("paper_learned_over_restrictive"), "%.2f×") << ")";
  }
  html << ".";
  if (summary.at("comparison").contains("learned_over_fixed_box") && modes.contains("fixed_box")) {
    html << " Learned over fixed box (the same stated verdict validity): "
         << FormatNumber(summary.at("comparison").at("learned_over_fixed_box"), "%.2f×") << ".";
  }
  // Every other mode against both baselines.
  const nlohmann::json& comparison = summary.at("comparison");
  for (const std::string& mode : order) {
    if (mode == "restrictive" || mode == "learned" || mode == "fixed_box") continue;
    if (comparison.contains("over_restrictive") && comparison.at("over_restrictive").contains(mode)) {
      html << " " << HtmlEscape(Label(mode)) << " over restrictive: " << FormatNumber(comparison.at("over_restrictive").at(mode), "%.2f×");
      if (modes.contains("fixed_box") && comparison.contains("over_fixed_box") && comparison.at("over_fixed_box").contains(mode)) {
        html << ", over fixed box: " << FormatNumber(comparison.at("over_fixed_box").at(mode), "%.2f×");
      }
      html << ".";
    }
  }
  if (ratio.is_null()) {
    html << " It is n/a because the restrictive ratio is 0 or missing (no restrictive flight, or none of its "
            "verdicts inside the evaluation region): the quotient is undefined.";
  }
  html << "</p>\n";
  bool region_empty = false;
  for (const std::string& mode : order) region_empty = region_empty || modes.at(mode).at("canyon_safe_ratio").is_null();
  if (region_empty) {
    html << "<p>A canyon safe ratio of n/a means that no verdict of that mode fell into the evaluation region (no "
            "non-empty 2 cm cell there), e.g. a flight that ended before the canyon.</p>\n";
  }
  if (!papers_canyon) {
    html << "<p>This is not the paper's canyon (scenario " << HtmlEscape(summary.at("scenario").get<std::string>())
         << "), so its figures are not compared with the paper's (24.99 % restrictive, 63.1 % learned, measured in "
            "the paper's canyon with a real Crazyflie; deploy/scenarios/canyon.textproto is that canyon).</p>\n";
  }
}

/// The heatmaps (paper Figs. 4–5) and the training figure.
void WriteSummaryFigures(std::ostream& html, const nlohmann::json& summary, const std::vector<std::string>& order) {
  const nlohmann::json& figures = summary.at("figures");
  html << "<h2>Safe ratio per 2 cm cell (paper Figs. 4–5)</h2>\n";
  for (const std::string& mode : order) {
    if (!figures.at("heatmaps").contains(mode)) continue;
    Figure(html, figures.at("heatmaps").at(mode).get<std::string>(), Label(mode) + ": safe verdicts / all verdicts per cell, all flights");
  }
  html << "<h2>Training</h2>\n";
  Figure(html, figures.at("training").get<std::string>(), "policy loss and training steps received, per flight");
}

/// One row of the per-flight table; an unusable flight says why.
void WriteFlightRow(std::ostream& html, const nlohmann::json& f) {
  const std::string recording = HtmlEscape(f.at("recording").get<std::string>());
  if (!f.at("usable").get<bool>()) {
    html << "<tr><td>" << HtmlEscape(f.at("mode").get<std::string>()) << " " << f.at("index").get<int>() + 1 << "</td><td>"
         << f.at("seed").get<unsigned long long>() << "</td><td colspan=\"10\"><b>not usable:</b> "
         << HtmlEscape(f.at("problem").get<std::string>()) << "</td><td>" << recording << "</td></tr>\n";  // it may not exist
    return;
  }
  std::string flags;
  if (f.at("recording_end").get<std::string>() != "clean") flags += " (" + HtmlEscape(f.at("recording_end").get<std::string>()) + ")";
  if (f.at("corrupt_records").get<long long>() > 0) flags += " (" + std::to_string(f.at("corrupt_records").get<long long>()) + " corrupt records)";
  html << "<tr><td>" << HtmlEscape(f.at("mode").get<std::string>()) << " " << f.at("index").get<int>() + 1 << "</td><td>"
       << f.at("seed").get<unsigned long long>() << "</td><td>" << (f.at("completed").get<bool>() ? "yes" : "no")
       << "</td><td>" << (f.at("collided").get<bool>() ? "<b>yes</b>" : "no") << "</td><td>"
       << FormatPercent(f.at("canyon_safe_ratio")) << "</td><td>" << FormatPercent(f.at("safe_share")) << "</td><td>"
       << f.at("training_steps").get<long long>() << "</td><td>" << f.at("skipped_training_steps").get<long long>()
       << "</td><td>" << FormatPercent(f.at("coverage")) << "</td><td>" << FormatPercent(f.at("verdict_validity"))
       << "</td><td>" << FormatNumber(f.at("tracking_error_m"), "%.1f cm", 100.0)
       << "</td><td>" << FormatNumber(f.at("duration_s"), "%.0f s") << "</td><td><a href=\"" << recording << "\">" << recording
       << "</a>" << flags << "</td></tr>\n";
}

/// The price of honesty: the learned flights re-decided under other bound rules (summary.json "price_of_honesty").
void WritePriceOfHonesty(std::ostream& html, const nlohmann::json& summary) {
  if (!summary.contains("price_of_honesty") || summary.at("price_of_honesty").empty()) return;
  const nlohmann::json& source = summary.at("price_of_honesty_source");
  html << "<h2>The price of honesty</h2>\n<p>The " << source.at("flights").get<int>() << " "
       << HtmlEscape(source.at("mode").get<std::string>())
       << " flight(s) re-decided offline by the shield under other bound rules: the states are the recorded ones, only the "
          "verdicts change. A rule's verdict validity is that of its own safe verdicts (their next N measured w in the "
          "rule's box). DLU k = 3 re-makes the paper rule's verdicts (its agreement with the recorded ones is listed).</p>\n";
  html << "<table>\n<tr><th>rule</th><th>canyon safe ratio</th><th>verdict validity (whole / open space / narrow part)</th>"
       << "<th>safe verdicts</th><th>decided</th><th>agree with recorded</th></tr>\n";
  for (const nlohmann::json& p : summary.at("price_of_honesty")) {
    html << "<tr><td>" << HtmlEscape(p.at("label").get<std::string>()) << "</td><td>" << FormatPercent(p.at("canyon_safe_ratio"))
         << "</td><td>" << FormatPercent(p.at("verdict_validity")) << " / " << FormatPercent(p.at("verdict_validity_open_space"))
         << " / " << FormatPercent(p.at("verdict_validity_narrow_part")) << "</td><td>" << p.at("safe_verdicts").get<long long>()
         << "</td><td>" << p.at("decided_safe_verdicts").get<long long>() << "</td><td>" << FormatPercent(p.at("agree_with_recorded"))
         << "</td></tr>\n";
  }
  html << "</table>\n";
  const nlohmann::json& figures = summary.at("figures");
  if (figures.contains("price_of_honesty")) {
    Figure(html, figures.at("price_of_honesty").get<std::string>(),
           "canyon safe ratio against verdict validity per rule, with each mode's own measured point");
  }
}

/// The per-flight table.
void WriteFlightTable(std::ostream& html, const nlohmann::json& summary) {
  html << "<h2>Flights</h2>\n<table>\n<tr><th>flight</th><th>seed</th><th>completed</th><th>collided</th>"
       << "<th>canyon safe ratio</th><th>safe share</th><th>training steps</th><th>skipped</th><th>coverage</th>"
       << "<th>verdict validity</th><th>tracking RMS</th><th>duration</th><th>recording</th></tr>\n";
  for (const nlohmann::json& f : summary.at("flights")) WriteFlightRow(html, f);
  html << "</table>\n";
}

/// The time series of each flight (paper Fig. 3).
void WriteFlightFigures(std::ostream& html, const nlohmann::json& summary) {
  const nlohmann::json& figures = summary.at("figures");
  html << "<h2>Time series per flight (paper Fig. 3)</h2>\n";
  for (const nlohmann::json& f : figures.at("flights")) {
    Figure(html, f.at("stem").get<std::string>(),
           Label(f.at("mode").get<std::string>()) + " flight " + std::to_string(f.at("index").get<int>() + 1) + ", seed " +
               std::to_string(f.at("seed").get<unsigned long long>()));
  }
}

}  // namespace

std::string RenderExperimentPage(const nlohmann::json& summary) {
  std::ostringstream html;
  WriteHead(html, summary);
  const std::vector<std::string> order = ReportOrder(summary.at("modes"));
  WriteModeTable(html, summary, order);
  WriteSummaryFigures(html, summary, order);
  WritePriceOfHonesty(html, summary);
  WriteFlightTable(html, summary);
  WriteFlightFigures(html, summary);
  html << "</body>\n</html>\n";
  return html.str();
}

}  // namespace skyshield::report
