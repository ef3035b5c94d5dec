#pragma once

// Checks that an experiment's run directory is complete and its files are what they claim to be: PNGs decode,
// SVGs and index.html parse as XML, every local link of the page resolves, summary.json has the documented keys.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace skyshield::cli::testing {

/// Decodes a PNG with cairo (libpng); returns its size, or {0, 0} with a gtest failure.
std::pair<int, int> DecodePng(const std::string& path);
/// Parses a file as XML with libxml2 (no recovery, no network); returns the root element's name, or "" with a
/// gtest failure (the parser's first error in the message).
std::string ParseXmlRoot(const std::string& path);
/// The relative targets of every img src and a href of an XHTML file.
std::vector<std::string> LocalLinks(const std::string& path);
/// Every check on a run directory written by WriteExperimentReport; returns summary.json.
nlohmann::json CheckRunDirectory(const std::string& run_dir);

}  // namespace skyshield::cli::testing
