// Progress on stderr for long runs: silent for the first second, then a line
// "label: done/total (rate/s, elapsed s, N s left)" at most every 0.5 s, and a final line.
// Thread-safe Add(). Add() throws Cancelled after Ctrl-C (core/cancel.h).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <ostream>
#include <string>

namespace posebench {

class Progress {
 public:
  // `out` may be nullptr (quiet).
  Progress(std::string label, int64_t total, std::ostream* out);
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
  std::atomic<int64_t> done_{0};
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_print_;
  bool printed_ = false;
  bool finished_ = false;
  std::mutex mutex_;
};

}  // namespace posebench
