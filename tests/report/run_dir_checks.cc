#include "run_dir_checks.h"

#include <cairo.h>
#include <libxml/parser.h>
#include <libxml/xpath.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "dds/recording_codec.h"
#include "recording/recording_format.h"
#include "recording/recording_writer.h"
#include "report/experiment_manifest.h"
#include "synthetic_flight.h"

namespace skyshield::testing {

std::pair<int, int> DecodePng(const std::string& path) {
  cairo_surface_t* surface = cairo_image_surface_create_from_png(path.c_str());
  const cairo_status_t status = cairo_surface_status(surface);
  std::pair<int, int> size{0, 0};
  if (status == CAIRO_STATUS_SUCCESS) {
    size = {cairo_image_surface_get_width(surface), cairo_image_surface_get_height(surface)};
  } else {
    ADD_FAILURE() << path << ": not a decodable PNG: " << cairo_status_to_string(status);
  }
  cairo_surface_destroy(surface);
  return size;
}

std::string ParseXmlRoot(const std::string& path) {
  xmlDocPtr doc = xmlReadFile(path.c_str(), nullptr, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
  if (doc == nullptr) {
    const xmlError* error = xmlGetLastError();
    ADD_FAILURE() << path << ": not well-formed XML: " << (error && error->message ? error->message : "unknown error");
    return "";
  }
  const xmlNode* root = xmlDocGetRootElement(doc);
  std::string name = root ? reinterpret_cast<const char*>(root->name) : "";
  xmlFreeDoc(doc);
  return name;
}

std::vector<std::string> LocalLinks(const std::string& path) {
  std::vector<std::string> links;
  xmlDocPtr doc = xmlReadFile(path.c_str(), nullptr, XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING);
  if (doc == nullptr) return links;
  xmlXPathContextPtr context = xmlXPathNewContext(doc);
  xmlXPathObjectPtr result = xmlXPathEvalExpression(reinterpret_cast<const xmlChar*>("//img/@src | //a/@href"), context);
  if (result && result->nodesetval) {
    for (int i = 0; i < result->nodesetval->nodeNr; ++i) {
      xmlChar* value = xmlNodeGetContent(result->nodesetval->nodeTab[i]);
      links.emplace_back(reinterpret_cast<const char*>(value));
      xmlFree(value);
    }
  }
  xmlXPathFreeObject(result);
  xmlXPathFreeContext(context);
  xmlFreeDoc(doc);
  return links;
}

nlohmann::json CheckRunDirectory(const std::string& run_dir) {
  namespace fs = std::filesystem;
  const fs::path dir(run_dir);
  nlohmann::json summary;
  {
    std::ifstream in(dir / "summary.json");
    EXPECT_TRUE(in.good()) << "no summary.json in " << run_dir;
    if (!in) return summary;
    summary = nlohmann::json::parse(in);
  }
  for (const std::string& mode : config::ShieldModeNames()) {
    if (!summary["modes"].contains(mode)) continue;
    for (const char* key : {"canyon_safe_ratio", "collisions", "training_steps", "skipped_training_steps", "coverage",
                            "tracking_error_m", "verify_time_us_p50", "verify_time_us_p99", "loop_latency_ms_p99", "seeds"}) {
      EXPECT_TRUE(summary["modes"][mode].contains(key)) << mode << "." << key;
    }
    // Verdict validity (DESIGN §3): a share in [0, 1], or null where no safe verdict's window was decided.
    const nlohmann::json& validity = summary["modes"][mode]["verdict_validity"];
    EXPECT_TRUE(validity.is_null() || (validity.get<double>() >= 0.0 && validity.get<double>() <= 1.0)) << mode << ": " << validity;
    for (const char* region : {"whole_flight", "open_space", "narrow_part"}) {
      const nlohmann::json& r = summary["modes"][mode]["verdict_validity_detail"][region];
      for (const char* key : {"validity", "undecidable_share", "per_value_miss_rate", "implied_per_value_miss_rate"}) {
        EXPECT_TRUE(r.contains(key)) << mode << "." << region << "." << key;
        const nlohmann::json& v = r[key];
        EXPECT_TRUE(v.is_null() || (v.get<double>() >= 0.0 && v.get<double>() <= 1.0)) << mode << "." << region << "." << key << ": " << v;
      }
      EXPECT_EQ(r["safe_verdicts"].get<long long>(),
                r["valid"].get<long long>() + r["invalid"].get<long long>() + r["undecidable"].get<long long>())
          << mode << "." << region;
    }
  }
  EXPECT_TRUE(summary.contains("scenario"));
  EXPECT_TRUE(summary.contains("seeds"));
  std::vector<std::string> stems;
  for (const auto& [mode, stem] : summary["figures"]["heatmaps"].items()) stems.push_back(stem.get<std::string>());
  for (const auto& f : summary["figures"]["flights"]) stems.push_back(f["stem"].get<std::string>());
  stems.push_back(summary["figures"]["training"].get<std::string>());
  // The price of honesty (the learned flights re-decided): its list, and its figure when there were flights.
  EXPECT_TRUE(summary["price_of_honesty"].is_array());
  for (const nlohmann::json& p : summary["price_of_honesty"]) {
    for (const char* key : {"rule", "parameter", "canyon_safe_ratio", "verdict_validity", "safe_verdicts"}) {
      EXPECT_TRUE(p.contains(key)) << "price_of_honesty." << key;
    }
    for (const char* key : {"canyon_safe_ratio", "verdict_validity", "agree_with_recorded"}) {
      EXPECT_TRUE(p[key].is_null() || (p[key].get<double>() >= 0.0 && p[key].get<double>() <= 1.0)) << key << ": " << p[key];
    }
  }
  EXPECT_EQ(summary["figures"].contains("price_of_honesty"), !summary["price_of_honesty"].empty());
  if (summary["figures"].contains("price_of_honesty")) stems.push_back(summary["figures"]["price_of_honesty"].get<std::string>());
  for (const std::string& stem : stems) {
    const auto [width, height] = DecodePng((dir / (stem + ".png")).string());
    EXPECT_GT(width, 100) << stem;
    EXPECT_GT(height, 100) << stem;
    EXPECT_EQ(ParseXmlRoot((dir / (stem + ".svg")).string()), "svg") << stem;
  }
  const std::string page = (dir / "index.html").string();
  EXPECT_EQ(ParseXmlRoot(page), "html");
  const std::vector<std::string> links = LocalLinks(page);
  EXPECT_GE(links.size(), 2 * stems.size());
  for (const std::string& link : links) {
    EXPECT_EQ(link.find("://"), std::string::npos) << "non-local link " << link;
    EXPECT_TRUE(fs::exists(dir / link)) << "broken link " << link;
  }
  return summary;
}

void WriteSyntheticRecording(const std::string& path, const std::vector<loop::TimedSample>& samples, config::ShieldMode mode,
                             uint64_t seed) {
  recording::proto::RecordingHeader header;
  header.set_drone_id("cf1");
  header.set_seed(seed);
  header.set_mode(recording::ShieldModeFromName(config::ShieldModeName(mode)));
  WriteSyntheticRecording(path, samples, std::move(header));
}

void WriteSyntheticRecording(const std::string& path, const std::vector<loop::TimedSample>& samples,
                             recording::proto::RecordingHeader header) {
  recording::RecordingWriter writer(path, std::move(header));
  for (const loop::TimedSample& t : samples) writer.Append(dds::EncodeRecordedSample(t.sample, t.receive_time_ns));
  writer.Close();
}

std::string MakeSyntheticRunDirectory(const std::string& name) {
  return MakeSyntheticRunDirectory(name, {config::ShieldMode::kRestrictive, config::ShieldMode::kLearned});
}

std::string MakeSyntheticRunDirectory(const std::string& name, const std::vector<config::ShieldMode>& modes) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir / "recordings");
  fs::copy_file(SmallCanyonPath(), dir / "scenario.textproto");
  const config::Scenario scenario = SmallCanyon();
  SyntheticFlightSpec restrictive, learned;
  restrictive.safe = [](int) { return false; };
  restrictive.trained = [](int) { return false; };
  learned.safe = [](int k) { return k % 2 == 0; };
  learned.trained = [](int k) { return k % 2 == 1; };
  report::ExperimentManifest manifest;
  manifest.scenario_name = scenario.name;
  manifest.created_utc = "2026-12-12T10:00:00Z";
  for (const config::ShieldMode mode : modes) {
    const std::string recording = std::string("recordings/") + config::ShieldModeName(mode) + "-1.skyrec";
    WriteSyntheticRecording((dir / recording).string(),
                            MakeSyntheticFlight(mode == config::ShieldMode::kRestrictive ? restrictive : learned, scenario), mode);
    manifest.flights.push_back({mode, 0, 1, recording});
  }
  report::WriteManifest(dir.string(), manifest);
  return dir.string();
}

}  // namespace skyshield::testing
