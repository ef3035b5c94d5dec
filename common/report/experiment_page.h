#pragma once

#include <string>

#include <nlohmann/json.hpp>

// The experiment's page (DESIGN §7, README "The experiment"): index.html of a run directory.

namespace skyshield::report {

/// index.html of a run directory, from its summary.json alone: the per-mode table next to the paper's figures,
/// the per-flight table and the figures (PNG, each linked to its SVG). Self-contained: inline style, relative
/// links only, no script, no network resource, so it renders offline. Written as well-formed XML (polyglot
/// HTML: void elements self-closed, no named entities beyond XML's), so an XML parser can check it.
/// @throws nlohmann::json::exception if `summary` lacks the fields WriteExperimentReport writes.
std::string RenderExperimentPage(const nlohmann::json& summary);

/// `text` with &, <, >, " and ' replaced by entities.
std::string HtmlEscape(const std::string& text);

}  // namespace skyshield::report
