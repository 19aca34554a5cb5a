#pragma once

// The console's progress bar: simulated time done, the real-time factor and the time left.
// On a terminal it redraws one line; into a file or pipe it prints a line every tenth.

#include <chrono>
#include <cstdio>

namespace cyclops::tools {

class ProgressBar {
 public:
  explicit ProgressBar(std::FILE* out);
  void Update(double done_s, double total_s);
  void Finish();

 private:
  std::FILE* out_;
  bool terminal_;
  int last_tenth_ = -1;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace cyclops::tools
