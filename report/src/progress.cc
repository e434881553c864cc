#include "graspdb/report/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace graspdb::report {
namespace {

std::string Seconds(double s) {
  char buffer[32];
  if (s < 60) {
    std::snprintf(buffer, sizeof buffer, "%.0f s", s);
  } else {
    const int minutes = int(s / 60);
    std::snprintf(buffer, sizeof buffer, "%d min %02d s", minutes, int(s - 60 * minutes));
  }
  return buffer;
}

std::string Count(double v) {
  char buffer[32];
  if (std::abs(v - std::round(v)) < 1e-9)
    std::snprintf(buffer, sizeof buffer, "%.0f", v);
  else
    std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

}  // namespace

bool Progress::Wanted(bool quiet) {
  if (quiet) return false;
  const char* ci = std::getenv("CI");
  if (ci && *ci && std::string(ci) != "0" && std::string(ci) != "false") return false;
  return isatty(STDERR_FILENO) == 1;
}

std::string Progress::Format(double done, double total, double elapsed_s) {
  std::string text = Count(done) + "/" + Count(total) + "  " + Seconds(elapsed_s) + " elapsed";
  // An estimate from the rate so far; none before the first unit is done.
  if (done > 0 && done < total) text += ", about " + Seconds(elapsed_s / done * (total - done)) + " left";
  return text;
}

Progress::Progress(std::string label, double total, bool quiet)
    : label_(std::move(label)), total_(total), enabled_(Wanted(quiet)), start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  if (drawn_) std::fputc('\n', stderr);
}

void Progress::Update(double done, const std::string& detail) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  // A terminal redrawn more than a few times a second only flickers.
  if (drawn_ && done < total_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string line = label_ + "  " + Format(done, total_, elapsed);
  if (!detail.empty()) line += " · " + detail;
  if (line.size() > 110) line.resize(110);
  std::fprintf(stderr, "\r\033[K%s", line.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::Clear() {
  if (!drawn_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  drawn_ = false;
}

}  // namespace graspdb::report
