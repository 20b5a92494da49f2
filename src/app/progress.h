#pragma once
// Progress of a long job on stderr: a redrawn bar (done/total, rate, ETA) on a terminal, plain
// lines at every 10 % otherwise (logs, CI).
#include <chrono>
#include <cstdint>
#include <string>

namespace crowdsynth {

class Progress {
 public:
  // Off for the whole process (`crowdsynth --quiet`): update() and finish() print nothing.
  static void set_quiet(bool quiet);

  Progress(std::string label, int64_t total, std::string unit = "frames");
  void update(int64_t done);
  void finish();

 private:
  std::string label_, unit_;
  int64_t total_;
  int64_t last_decile_ = -1;
  bool tty_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace crowdsynth
