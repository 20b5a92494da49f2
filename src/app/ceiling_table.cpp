#include "app/ceiling_table.h"

#include <cstdarg>
#include <cstdio>

namespace crowdsynth {
namespace {

std::string printf_string(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string printf_string(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof(buffer), format, args);
  va_end(args);
  return buffer;
}

// 1234567 "triangles/s" -> "1.23 M triangles/s", 999 -> "999 triangles/s"; a unit symbol
// ("B/s") takes the prefix without a space: "1.23 MB/s".
std::string si(double value, const char* unit) {
  const char* prefixes[] = {"", "k", "M", "G", "T"};
  int p = 0;
  while (value >= 999.5 && p < 4) {
    value /= 1000.0;
    ++p;
  }
  const bool symbol = unit[0] == 'B';
  return printf_string("%.3g %s%s%s", value, prefixes[p], p > 0 && !symbol ? " " : "", unit);
}

double ceiling_ms(double work, const CeilingMeasurement& m) {
  const double rate = m.rate();
  return rate > 0.0 ? work / rate * 1e3 : 0.0;
}

std::string ceiling_row(const char* name, const std::string& what, const CeilingMeasurement& m,
                        const std::string& rate) {
  return printf_string("| %s | %s | %u x %u | %.3f | %.0f %% | %s |\n", name, what.c_str(),
                       m.repetitions, m.runs, m.unit_ms, m.spread * 100.0, rate.c_str());
}

// "| pass | ceiling | ratio " cells of one pass.
std::string ratio_cells(double pass_ms, double ceiling) {
  if (ceiling <= 0.0) return printf_string("| %.2f | - | - ", pass_ms);
  return printf_string("| %.2f | %.2f | %.1fx ", pass_ms, ceiling, pass_ms / ceiling);
}

}  // namespace

PassCeilings pass_ceilings(const DeviceCeilings& c, const PassWork& w) {
  PassCeilings p;
  p.osc_mix_ms = ceiling_ms(w.characters, c.rk4_lut);
  p.fk_ms = ceiling_ms(w.fk_bytes, c.store);
  p.shadow_ms = ceiling_ms(1.0, c.depth_clear) + ceiling_ms(w.shadow_triangles, c.depth_only);
  p.draw_ms = ceiling_ms(1.0, c.frame_target) + ceiling_ms(w.view_triangles, c.empty_fragment) +
              ceiling_ms(w.pixels, c.fill);
  return p;
}

std::string format_ceiling_table(const DeviceCeilings& c) {
  std::string out = printf_string("Ceilings of %s (what the device needs for the work alone):\n\n",
                                  c.device.c_str());
  out +=
      "| ceiling | one repetition | repetitions x runs | GPU ms per repetition (median) | spread | "
      "rate |\n";
  out += "|:--|:--|---:|---:|---:|---:|\n";
  const std::string patches =
      printf_string("%u instances of a %u-triangle patch", c.draw_instances, c.patch_triangles);
  const std::string view = printf_string("%ux%u %ux", c.width, c.height, c.samples);
  out += ceiling_row(
      "depth-only triangles",
      patches + printf_string(", D32 %ux%u, no fragment shader", c.depth_size, c.depth_size),
      c.depth_only, si(c.depth_only.rate(), "triangles/s"));
  out += ceiling_row("empty-fragment triangles",
                     patches + ", RGBA8 + D32 " + view + ", constant colour", c.empty_fragment,
                     si(c.empty_fragment.rate(), "triangles/s"));
  out += ceiling_row("fill rate", "full-screen triangle, RGBA8 " + view + ", constant colour",
                     c.fill, si(c.fill.rate(), "pixels/s"));
  out += ceiling_row(
      "depth clear", printf_string("D32 %ux%u (the sun's shadow map)", c.depth_size, c.depth_size),
      c.depth_clear, si(c.depth_clear.rate() * double(c.depth_size) * c.depth_size, "pixels/s"));
  out += ceiling_row("frame target",
                     "RGBA8 + D32 " + view + " cleared" +
                         (c.samples > 1 ? ", resolved to 1x" : std::string()) + " (each frame's)",
                     c.frame_target,
                     si(c.frame_target.rate() * double(c.width) * c.height, "pixels/s"));
  out +=
      ceiling_row("store-only compute",
                  printf_string("%u characters x %u skin matrices of 48 B", c.characters, c.joints),
                  c.store, si(c.store.rate(), "B/s"));
  out += ceiling_row(
      "RK4 + LUT compute",
      printf_string("%u characters x %u oscillators, %u RK4 substeps, %u bilinear RGBA32F samples "
                    "(%ux%u maps)",
                    c.characters, c.sources, c.substeps, c.sources * c.lut_groups, c.lut_resolution,
                    c.lut_resolution),
      c.rk4_lut, si(c.rk4_lut.rate(), "characters/s"));
  out +=
      "\nEach ceiling: repetitions recorded between two GPU timestamps in one submission, as\n"
      "many as fill the target time; one warm-up run, then the median of the timed runs, each\n"
      "less the fixed cost of a run (a render pass's clear); spread = (max - min) / median of\n"
      "the runs. Patches: a grid mesh the size of a distant figure\n"
      "(shaders/shared/ceiling_layout.h), vertices pulled from a storage buffer, every fragment\n"
      "passing the depth test. Store-only: FK's skin matrices with no loads or arithmetic.\n"
      "RK4 + LUT: the oscillators' and the mix's per-character arithmetic and map reads without\n"
      "the style blend.\n";
  return out;
}

std::string format_pass_ceiling_table(const DeviceCeilings& c, std::span<const PassWork> rows) {
  std::string out =
      "| characters | skinning | oscillators + mix | RK4 + LUT ceiling | ratio | FK | store-only "
      "ceiling | ratio | "
      "sun shadow map | clear + depth-only ceiling | ratio | draw | target + empty-fragment + fill "
      "ceiling | ratio |\n"
      "|---:|:--|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const PassWork& w : rows) {
    const PassCeilings p = pass_ceilings(c, w);
    out += printf_string("| %d | %s ", w.characters, w.skinning.c_str());
    out += ratio_cells(w.osc_mix_ms, p.osc_mix_ms) + ratio_cells(w.fk_ms, p.fk_ms) +
           ratio_cells(w.shadow_ms, p.shadow_ms) + ratio_cells(w.draw_ms, p.draw_ms) + "|\n";
  }
  out +=
      "\nms per frame; ratio = pass / ceiling (1.0x: the pass runs at what the device needs for\n"
      "its work alone). Oscillators + mix: characters at the RK4 + LUT rate (the style blend is\n"
      "the pass's own). FK: its output (skin matrices, foot feedback, bounds) at the store-only\n"
      "rate. Sun shadow map: the clear plus the casters' triangles at the depth-only rate; the\n"
      "casters are counted by the CPU twin of the sun's cull (classify_character) on the last\n"
      "frame's bounds. Draw: the frame target's clear (and MSAA resolve), the view's triangles\n"
      "at the empty-fragment rate and one full-screen layer at the fill rate (the ground);\n"
      "skinning, shading, fog and contact shadows are the pass's own. Below 1.0x the ceiling\n"
      "does not bound the pass as timed: its work is cheaper than the ceiling's, its timestamps\n"
      "miss part of it, or the machine was busier while the ceilings ran (they are measured\n"
      "once, before the sizes).\n";
  return out;
}

}  // namespace crowdsynth
