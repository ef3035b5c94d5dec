# The experiment's report, DDS-free: run-directory manifest, summary.json (every *ToJson of the measures, the
# machine-dependent keys), figures (common/plot), index.html, number formatting, the price of honesty (recorded
# flights re-decided by the shield under other bound rules); the manifest of a run made from recordings alone; and the `skyshield dlu` replay's CSV in and JSON out.
skyshield_add_library(report
  SOURCES dlu_replay.cc experiment_figures.cc experiment_manifest.cc experiment_page.cc experiment_report.cc
          number_format.cc price_of_honesty.cc recordings_manifest.cc summary_json.cc
  DEPS skyshield::metrics skyshield::config skyshield::dynamics skyshield::learning skyshield::plot skyshield::recording skyshield::shield
       skyshield::util
       nlohmann_json::nlohmann_json)
