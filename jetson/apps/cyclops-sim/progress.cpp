#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <string>

namespace cyclops::tools {

ProgressBar::ProgressBar(std::FILE* out)
    : out_(out), terminal_(isatty(fileno(out)) != 0), start_(std::chrono::steady_clock::now()) {}

void ProgressBar::Update(double done_s, double total_s) {
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double fraction = std::clamp(done_s / total_s, 0.0, 1.0);
  const double rtf = wall > 0.0 ? done_s / wall : 0.0;
  const double eta = rtf > 0.0 ? (total_s - done_s) / rtf : 0.0;
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(fraction * kWidth);
    const std::string bar = std::string(static_cast<std::size_t>(filled), '#') +
                            std::string(static_cast<std::size_t>(kWidth - filled), '-');
    std::fprintf(out_, "\r[%s] %3.0f%%  %.0f/%.0f s simulated  %.1fx real time  ETA %.0f s ",
                 bar.c_str(), 100.0 * fraction, done_s, total_s, rtf, eta);
    std::fflush(out_);
    return;
  }
  const int tenth = static_cast<int>(fraction * 10.0);
  if (tenth > last_tenth_) {
    last_tenth_ = tenth;
    std::fprintf(out_, "progress %3d%%  %.0f/%.0f s simulated  %.1fx real time  ETA %.0f s\n",
                 tenth * 10, done_s, total_s, rtf, eta);
  }
}

void ProgressBar::Finish() {
  if (terminal_) {
    std::fprintf(out_, "\n");
  }
}

}  // namespace cyclops::tools
