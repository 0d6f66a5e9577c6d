#include "claydem/run/stage_progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "claydem/io/number_text.h"

namespace claydem::run {

std::string duration_text(double s) {
  char b[32];
  if (s < 90.0)
    std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 5400.0)
    std::snprintf(b, sizeof b, "%.0f min", s / 60.0);
  else
    std::snprintf(b, sizeof b, "%.1f h", s / 3600.0);
  return b;
}

bool progress_on_terminal() {
  return ::isatty(::fileno(stderr)) == 1;
}

StageProgress::StageProgress(std::string stage, int64_t max_steps, double max_time_s,
                             bool may_stop_early, int64_t n_start, double t_start,
                             Clock::time_point start)
    : stage_(std::move(stage)),
      max_steps_(max_steps),
      max_time_(max_time_s),
      early_(may_stop_early),
      f_start_(0.0),
      start_(start),
      last_(start),
      terminal_(progress_on_terminal()) {
  f_start_ = std::max(0.0, fraction(n_start, t_start));
}

double StageProgress::fraction(int64_t n, double t) const {
  double f = -1.0;
  if (max_steps_ > 0) f = std::max(f, static_cast<double>(n) / static_cast<double>(max_steps_));
  if (max_time_ > 0.0) f = std::max(f, t / max_time_);
  return f < 0.0 ? f : std::min(f, 1.0);
}

std::string StageProgress::text(int64_t n, int64_t n_part, double t, double elapsed_s,
                                size_t particles, int64_t broken, const std::string& extra) const {
  char b[320];
  std::string done;
  const double f = fraction(n, t);
  if (f > 0.0) {
    // the time left at the pace of this part of the run
    const double rate = elapsed_s > 0.0 ? (f - f_start_) / elapsed_s : 0.0;
    std::snprintf(b, sizeof b, "  %s%.0f %%", early_ ? "at most " : "", 100.0 * f);
    done = b;
    if (rate > 0.0) done += ", " + duration_text((1.0 - f) / rate) + " left";
  }
  std::snprintf(
      b, sizeof b, "[%s] step %lld  t = %s s%s  %s particle-steps/s  broken bonds %lld",
      stage_.c_str(), static_cast<long long>(n), io::human(t).c_str(), done.c_str(),
      io::human(elapsed_s > 0.0 ? static_cast<double>(n_part) * particles / elapsed_s : 0.0)
          .c_str(),
      static_cast<long long>(broken));
  std::string line = b;
  if (!extra.empty()) line += "  " + extra;
  if (line.size() > 300) line.resize(300);
  return line;
}

void StageProgress::update(int64_t n, int64_t n_part, double t, const step::Simulation& sim,
                           const std::string& extra) {
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (terminal_) {
    if (now - last_ <= std::chrono::seconds(1)) return;
  } else {
    const double f = fraction(n, t);
    if (f >= 0.0) {
      const int step = static_cast<int>(std::floor(20.0 * f));  // 5 % steps
      if (step <= printed_step_) return;
      printed_step_ = step;
    } else if (now - last_ <= std::chrono::seconds(30)) {
      return;
    }
  }
  last_ = now;
  const std::string line = text(n, n_part, t, elapsed, sim.particles.size(),
                                sim.broken_tensile + sim.broken_shear, extra);
  if (terminal_)
    std::fprintf(stderr, "\r%s   ", line.c_str());
  else
    std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

void StageProgress::done(int64_t steps, double simulated_s, double wall_s,
                         const std::string& reason) {
  std::fprintf(stderr, "%s[%s] done: %lld steps, %s s simulated, %s s wall (%s)%s\n",
               terminal_ ? "\r" : "", stage_.c_str(), static_cast<long long>(steps),
               io::human(simulated_s).c_str(), io::human(wall_s).c_str(), reason.c_str(),
               terminal_ ? "                    " : "");
}

}  // namespace claydem::run
