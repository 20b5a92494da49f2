#pragma once
// The learning report (learning_report.h) as markdown tables and as JSON with every number, and
// the files `crowdsynth learn --report DIR` writes: DIR/learning_report.md,
// DIR/learning_report.json and the plots (learning_report_plots.h).
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/learning_report.h"

namespace crowdsynth::learn {

// Markdown: run, data set (styles, clips, rejected cycles, dropped DOFs), the 3-vs-6 claim, then
// per case the VAF-vs-n tables (pooled and mean cycles). `plots` (file names relative to the
// report) are linked at the end when given.
std::string report_markdown(const LearningReport& report, const std::vector<std::string>& plots = {});

// JSON with every table of the markdown and every VAF (NaN -> null), the case scales and the
// model fit's sources, delays and weights.
nlohmann::json report_json(const LearningReport& report);

// Writes `text` to `path` through a temporary file and a rename (HOUSE_STYLE: no half files).
// Throws std::runtime_error when the file cannot be written.
void write_text_file(const std::filesystem::path& path, const std::string& text);

struct WrittenReport {
  std::vector<std::filesystem::path> files;  // everything written, plots included
  std::vector<std::string> warnings;         // e.g. gnuplot missing: plots skipped
};

// Creates `dir` and writes the markdown, the JSON and the plots. Throws std::runtime_error when
// a file cannot be written; a plot failure is a warning, not an error.
WrittenReport write_learning_report(const LearningReport& report, const std::filesystem::path& dir);

}  // namespace crowdsynth::learn
