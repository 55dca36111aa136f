#include "core/progress.h"

#include <unistd.h>

#include <iostream>

#include <fmt/format.h>

#include "core/cancel.h"

namespace posebench {

bool IsTerminalStream(const std::ostream* out) {
  if (out == &std::cerr || out == &std::clog) return isatty(STDERR_FILENO) == 1;
  if (out == &std::cout) return isatty(STDOUT_FILENO) == 1;
  return false;  // a string stream, a file: never a terminal
}

Progress::Progress(std::string label, int64_t total, std::ostream* out, ProgressStyle style)
    : label_(std::move(label)),
      total_(total),
      out_(out),
      redraw_(style == ProgressStyle::kRedraw ||
              (style == ProgressStyle::kAuto && IsTerminalStream(out))),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Add(int64_t count) {
  ThrowIfCancelled();  // every loop that reports progress stops on Ctrl-C (core/cancel.h)
  const int64_t done = done_ += count;
  if (out_ == nullptr) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < std::chrono::seconds(1)) return;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || finished_) return;
  if (redraw_) {
    if (now - last_print_ < std::chrono::milliseconds(500)) return;
  } else {
    // A log gets a line every 5 s, or when the run has done a further tenth of its total.
    const int64_t decile = total_ > 0 ? done * 10 / total_ : 0;
    if (now - last_print_ < std::chrono::seconds(5) && decile <= last_decile_) return;
    last_decile_ = decile;
  }
  last_print_ = now;
  Print(false);
}

void Progress::Finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (out_ != nullptr && printed_) Print(true);
}

void Progress::Print(bool final_line) {
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int64_t done = done_.load();
  const double rate = seconds > 0.0 ? static_cast<double>(done) / seconds : 0.0;
  // Time left at the rate so far, while running (the final line gives the elapsed time only).
  const std::string left =
      !final_line && rate > 0.0 && total_ > done
          ? fmt::format(", {:.0f} s left", static_cast<double>(total_ - done) / rate)
          : "";
  const std::string line =
      fmt::format("{}: {}/{} ({:.0f}/s, {:.1f} s{})", label_, done, total_, rate, seconds, left);
  if (redraw_) {
    *out_ << '\r' << line << (final_line ? "\n" : "") << std::flush;
  } else {
    *out_ << line << '\n' << std::flush;
  }
  printed_ = true;
}

}  // namespace posebench
