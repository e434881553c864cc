// Progress of long work on a terminal: one line on stderr, redrawn in place,
// "compiling models  3/5  12 s elapsed, about 8 s left · can". Silent where
// nobody watches: stderr not a terminal (CI logs, pipes), CI set in the
// environment, or the tool's --quiet.
#pragma once

#include <chrono>
#include <string>

namespace graspdb::report {

class Progress {
 public:
  // `total` units of work; `quiet` silences it whatever the terminal.
  Progress(std::string label, double total, bool quiet = false);
  ~Progress();  // ends the line, if one was drawn
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // `done` of total units so far; `detail` says what is being done now.
  void Update(double done, const std::string& detail = "");
  // Erases the line, so ordinary output can follow on a clean line.
  void Clear();
  bool enabled() const { return enabled_; }

  // Whether progress would be shown: a terminal on stderr, no CI, not quiet.
  static bool Wanted(bool quiet);
  // "3/5  12 s elapsed, about 8 s left": the text Update draws (tests).
  static std::string Format(double done, double total, double elapsed_s);

 private:
  std::string label_;
  double total_ = 0;
  bool enabled_ = false;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace graspdb::report
