// Progress on stderr for long runs: silent for the first second, then
// "label: done/total (rate/s, elapsed s, N s left)". On a terminal the line is redrawn in place
// ('\r') at most every 0.5 s; on anything else (a Slurm log, CI, a file, the demo's log) one
// plain '\n'-terminated line at most every 5 s or at each further 10 % of the total, so a log
// stays a readable list of lines. A final line ends either. Thread-safe Add(). Add() throws
// Cancelled after Ctrl-C (core/cancel.h). Nothing at all is written to a null stream (--quiet).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <ostream>
#include <string>

namespace posebench {

enum class ProgressStyle {
  kAuto,    // kRedraw when `out` is std::cerr/std::clog on a terminal (or std::cout on one)
  kRedraw,  // '\r' redraws in place
  kLines,   // plain lines, every 5 s or 10 %
};

// Whether `out` is one of the standard streams and its file descriptor is a terminal.
bool IsTerminalStream(const std::ostream* out);

class Progress {
 public:
  // `out` may be nullptr (quiet).
  Progress(std::string label, int64_t total, std::ostream* out,
           ProgressStyle style = ProgressStyle::kAuto);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void Add(int64_t count = 1);
  void Finish();

 private:
  void Print(bool final_line);

  std::string label_;
  int64_t total_;
  std::ostream* out_;
  bool redraw_;
  std::atomic<int64_t> done_{0};
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  int64_t last_decile_ = 0;  // kLines: the last tenth of the total a line was printed for
  bool printed_ = false;
  bool finished_ = false;
  std::mutex mutex_;
};

}  // namespace posebench
