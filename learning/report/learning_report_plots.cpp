#include "report/learning_report_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "report/learning_report_write.h"

namespace crowdsynth::learn {

namespace {

// Delays of a source in DOFs where it has less than this fraction of its largest |weight| are
// not identifiable (the delay of a near-zero term hardly changes the fit) and are greyed out.
constexpr double kDelayWeightFraction = 0.05;

std::string fmt(double v) {
  if (!std::isfinite(v)) return "NaN";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// Quote for gnuplot double-quoted strings (labels): escape backslash and quote.
std::string gq(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

const char* kTerminal = "set terminal pngcairo noenhanced font \"DejaVu Sans,12\" size ";

std::string tics(const std::vector<std::string>& labels) {
  std::string out = "(";
  for (std::size_t i = 0; i < labels.size(); ++i) out += (i ? ", " : "") + gq(labels[i]) + " " + std::to_string(i);
  return out + ")";
}

void sources_plot(const MixtureModel& m, const std::filesystem::path& data, std::ostringstream& gp) {
  std::ostringstream d;
  const int t_len = m.samples;
  for (int t = 0; t <= t_len; ++t) {
    d << fmt(100.0 * t / t_len);
    for (int j = 0; j < m.source_count(); ++j) d << " " << fmt(m.sources(j, t % t_len));
    d << "\n";
  }
  write_text_file(data / "sources.dat", d.str());
  gp << "reset\n" << kTerminal << "1000,600\nset output '../sources.png'\n"
     << "set title " << gq("Anechoic sources of the model (n = " + std::to_string(m.source_count()) +
                           ") over one gait cycle") << "\n"
     << "set xlabel \"gait cycle (%, 0 = left heel strike)\"\nset ylabel \"source value (unit RMS)\"\n"
     << "set grid\nset key outside right top\nset xrange [0:100]\n"
     << "plot for [j=2:" << m.source_count() + 1
     << "] 'sources.dat' using 1:j with lines lw 2.5 title sprintf(\"source %d\", j-1)\n";
}

void heatmap_common(std::ostringstream& gp, int cols, int rows, const std::vector<std::string>& xlabels,
                    const std::vector<std::string>& ylabels) {
  gp << "set xrange [-0.5:" << cols - 0.5 << "]\nset yrange [" << rows - 0.5 << ":-0.5]\n"
     << "set xtics " << tics(xlabels) << " rotate by 45 right font \",10\"\n"
     << "set ytics " << tics(ylabels) << " font \",9\"\nset tics scale 0\n"
     << "set palette defined (-1 \"#2166ac\", 0 \"#f7f7f7\", 1 \"#b2182b\")\n";
}

void weights_plot(const LearningReport& r, const std::filesystem::path& data, std::ostringstream& gp) {
  const MixtureModel& m = r.run.fit.model;
  const int n = m.source_count(), g = m.group_count(), dofs = m.dof_count();
  std::ostringstream d;
  double peak = 0.0;
  for (int i = 0; i < dofs; ++i) {
    for (int s = 0; s < g; ++s)
      for (int j = 0; j < n; ++j) {
        const double w = m.weights[static_cast<std::size_t>(s)](i, j);
        peak = std::max(peak, std::abs(w));
        d << (s || j ? " " : "") << fmt(w);
      }
    d << "\n";
  }
  write_text_file(data / "weights.dat", d.str());
  std::vector<std::string> xl;
  for (int s = 0; s < g; ++s)
    for (int j = 0; j < n; ++j)
      xl.push_back((static_cast<std::size_t>(s) < r.training.styles.size() ? r.training.styles[static_cast<std::size_t>(s)].name
                                                                           : "style " + std::to_string(s)) +
                   " s" + std::to_string(j + 1));
  gp << "reset\n" << kTerminal << std::max(900, 150 + 45 * n * g) << "," << 300 + 22 * dofs
     << "\nset output '../weights.png'\n";
  heatmap_common(gp, n * g, dofs, xl, r.training.kept_names);
  gp << "set title " << gq("Weights per style (anechoic model, n = " + std::to_string(n) +
                          "): columns style x source, rows DOFs") << "\n"
     << "set xlabel \"style, source\"\nset ylabel \"DOF\"\n"
     << "set cblabel \"weight (rad per unit source; root_height: m)\"\n"
     << "set cbrange [" << fmt(-peak) << ":" << fmt(peak) << "]\n";
  for (int s = 1; s < g; ++s)
    gp << "set arrow from first " << s * n - 0.5 << ", graph 0 to first " << s * n - 0.5
       << ", graph 1 nohead front lw 2 lc rgb \"black\"\n";
  gp << "plot 'weights.dat' matrix with image notitle\n";
}

void delays_plot(const LearningReport& r, const std::filesystem::path& data, std::ostringstream& gp) {
  const MixtureModel& m = r.run.fit.model;
  const int n = m.source_count(), dofs = m.dof_count();
  Eigen::MatrixXd wmax = Eigen::MatrixXd::Zero(dofs, n);
  for (const Eigen::MatrixXd& w : m.weights) wmax = wmax.cwiseMax(w.cwiseAbs());
  std::ostringstream d;
  for (int i = 0; i < dofs; ++i) {
    for (int j = 0; j < n; ++j) {
      const bool shown = wmax(i, j) >= kDelayWeightFraction * wmax.col(j).maxCoeff();
      d << (j ? " " : "") << (shown ? fmt(100.0 * m.delays(i, j) / m.samples) : "NaN");
    }
    d << "\n";
  }
  write_text_file(data / "delays.dat", d.str());
  std::vector<std::string> xl;
  for (int j = 0; j < n; ++j) xl.push_back("source " + std::to_string(j + 1));
  gp << "reset\n" << kTerminal << 700 << "," << 300 + 22 * dofs << "\nset output '../delays.png'\n";
  heatmap_common(gp, n, dofs, xl, r.training.kept_names);
  gp << "set title \"Delays tau_ij (anechoic model), % of the gait cycle\\n"
        "grey: |weight| < 5% of the source's largest (delay not identifiable)\"\n"
     << "set xlabel \"source\"\nset ylabel \"DOF\"\nset cblabel \"delay (% of cycle; + = later)\"\n"
     << "set cbrange [-50:50]\n"
     << "set object 1 rectangle from graph 0,0 to graph 1,1 behind fillcolor rgb \"#bbbbbb\" "
        "fillstyle solid noborder\n"
     << "plot 'delays.dat' matrix with image notitle\n";
}

void vaf_data(const SweepCase& c, const std::filesystem::path& file) {
  std::ostringstream d;
  d << "# n; pooled: anechoic pca fastica train, anechoic(W) anechoic(W+tau) pca fastica held-out; "
       "then the same for mean cycles\n";
  const int rows = c.methods.empty() ? 0 : static_cast<int>(c.methods[0].rows.size());
  for (int n = 1; n <= rows; ++n) {
    d << n;
    for (int kind = 0; kind < 2; ++kind) {
      auto get = [&](const VafPair& v) { return kind ? v.means : v.pooled; };
      const SweepRow& a = c.methods[0].rows[static_cast<std::size_t>(n - 1)];
      const SweepRow& p = c.methods[1].rows[static_cast<std::size_t>(n - 1)];
      const SweepRow& f = c.methods[2].rows[static_cast<std::size_t>(n - 1)];
      for (double v : {get(a.training), get(p.training), get(f.training), get(a.held_weights),
                       get(a.held_delays), get(p.held_weights), get(f.held_weights)})
        d << " " << fmt(v);
    }
    d << "\n";
  }
  write_text_file(file, d.str());
}

// One figure per data set and VAF kind: 2 x 2 panels (raw / unit variance x training / held-out).
void vaf_plot(const std::vector<const SweepCase*>& cases, bool means, const std::string& name,
              std::ostringstream& gp) {
  const std::string kind = means ? "mean cycles" : "pooled over cycles";
  gp << "reset\n" << kTerminal << "1300,1000\nset output '../" << name << "'\n"
     << "set multiplot layout 2,2 title " << gq("VAF vs number of sources: " + cases[0]->data + ", " + kind)
     << " font \",14\"\n";
  const int off = means ? 7 : 0;
  for (const SweepCase* c : cases) {
    const std::string file = "vaf_" + slug(c->data) + (c->unit_variance ? "_unit" : "_raw") + ".dat";
    const std::string scaling = c->unit_variance ? "unit-variance DOFs" : "raw DOFs";
    for (int held = 0; held < 2; ++held) {
      gp << "set title " << gq(std::string(held ? "held-out (refit weights)" : "training") + ", " + scaling)
         << "\nset xlabel \"sources n\"\nset ylabel \"VAF\"\nset grid\nset key bottom right\n"
         << "set xrange [0.8:" << (c->methods.empty() ? 8 : c->methods[0].rows.size()) + 0.2 << "]\n"
         << "set yrange [*:1.02]\nset xtics 1\n";
      const double ceiling = held ? c->held_out_ceiling : c->training_ceiling;
      std::string ceil_term;
      if (!means && std::isfinite(ceiling))
        ceil_term = ", " + fmt(ceiling) + " with lines dt 2 lw 1.5 lc rgb \"gray40\" title \"ceiling (cycle scatter)\"";
      if (!held) {
        gp << "plot '" << file << "' using 1:" << 2 + off << " with linespoints lw 2 pt 7 lc rgb \"#d62728\" title \"anechoic\", "
           << "'' using 1:" << 3 + off << " with linespoints lw 2 pt 6 ps 1.6 lc rgb \"#1f77b4\" title \"PCA\", "
           << "'' using 1:" << 4 + off << " with linespoints lw 1.5 dt 3 pt 2 lc rgb \"#2ca02c\" title \"FastICA\"" << ceil_term << "\n";
      } else if (c->held_out_trials == 0) {
        gp << "set label 1 \"no held-out cycles\" at graph 0.5, 0.5 center\nplot NaN notitle\nunset label 1\n";
      } else {
        gp << "plot '" << file << "' using 1:" << 5 + off << " with linespoints lw 2 pt 7 lc rgb \"#d62728\" title \"anechoic (W)\", "
           << "'' using 1:" << 6 + off << " with linespoints lw 2 dt 2 pt 5 lc rgb \"#ff7f0e\" title \"anechoic (W + delays)\", "
           << "'' using 1:" << 7 + off << " with linespoints lw 2 pt 6 ps 1.6 lc rgb \"#1f77b4\" title \"PCA (W)\", "
           << "'' using 1:" << 8 + off << " with linespoints lw 1.5 dt 3 pt 2 lc rgb \"#2ca02c\" title \"FastICA (W)\"" << ceil_term << "\n";
      }
    }
  }
  gp << "unset multiplot\n";
}

}  // namespace

bool gnuplot_available() { return std::system("gnuplot --version > /dev/null 2>&1") == 0; }

PlotResult write_report_plots(const LearningReport& r, const std::filesystem::path& dir) {
  PlotResult out;
  if (!gnuplot_available()) {
    out.warnings.push_back("gnuplot not found: plots skipped (install gnuplot-nox)");
    return out;
  }
  const std::filesystem::path data = dir / "plot_data";
  std::filesystem::create_directories(data);
  std::ostringstream gp;
  std::vector<std::string> names;
  const MixtureModel& m = r.run.fit.model;
  if (m.source_count() > 0 && m.dof_count() == static_cast<int>(r.training.kept_names.size())) {
    sources_plot(m, data, gp);
    weights_plot(r, data, gp);
    delays_plot(r, data, gp);
    names = {"sources.png", "weights.png", "delays.png"};
  }
  std::vector<std::string> datasets;
  for (const SweepCase& c : r.cases) {
    vaf_data(c, data / ("vaf_" + slug(c.data) + (c.unit_variance ? "_unit" : "_raw") + ".dat"));
    if (std::find(datasets.begin(), datasets.end(), c.data) == datasets.end()) datasets.push_back(c.data);
  }
  for (const std::string& ds : datasets) {
    std::vector<const SweepCase*> cs;
    for (const SweepCase& c : r.cases)
      if (c.data == ds) cs.push_back(&c);
    for (bool means : {false, true}) {
      const std::string name = std::string(means ? "vaf_means_" : "vaf_pooled_") + slug(ds) + ".png";
      vaf_plot(cs, means, name, gp);
      names.push_back(name);
    }
  }
  write_text_file(data / "plots.gp", gp.str());
  const std::string cmd = "cd " + shell_quote(data.string()) + " && gnuplot plots.gp > gnuplot.log 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    out.warnings.push_back("gnuplot failed (see " + (data / "gnuplot.log").string() + "): plots skipped");
    return out;
  }
  for (const std::string& n : names)
    if (std::filesystem::is_regular_file(dir / n)) out.files.push_back(dir / n);
  return out;
}

}  // namespace crowdsynth::learn
