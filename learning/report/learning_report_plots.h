#pragma once
// Plots of the learning report, drawn by gnuplot (pngcairo) from a generated script and data files:
//   sources.png               the model fit's sources over one gait cycle
//   weights.png               its weight matrix, DOF x (style, source), heatmap
//   delays.png                its delays, DOF x source, % of the cycle, heatmap
//   vaf_pooled_<data>.png     VAF vs n, three methods, training / held-out x raw / unit variance
//   vaf_means_<data>.png      the same for the per-style mean cycles
// The script and data go to DIR/plot_data/. gnuplot is an optional tool: when it is missing or
// fails the plots are skipped with a warning (the report itself is complete without them).
#include <filesystem>
#include <string>
#include <vector>

#include "report/learning_report.h"

namespace crowdsynth::learn {

struct PlotResult {
  std::vector<std::filesystem::path> files;  // the PNGs written
  std::vector<std::string> warnings;
};

// Writes the plot data and script under dir/plot_data and runs gnuplot. Never throws for a
// missing or failing gnuplot (warnings instead); throws std::runtime_error when the data files
// cannot be written.
PlotResult write_report_plots(const LearningReport& report, const std::filesystem::path& dir);

// True when `gnuplot` can be run (it answers --version).
bool gnuplot_available();

}  // namespace crowdsynth::learn
