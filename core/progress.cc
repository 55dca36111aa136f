#include "core/progress.h"

#include <fmt/format.h>

#include "core/cancel.h"

namespace posebench {

Progress::Progress(std::string label, int64_t total, std::ostream* out)
    : label_(std::move(label)),
      total_(total),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {}

Progress::~Progress() { Finish(); }

void Progress::Add(int64_t count) {
  ThrowIfCancelled();  // every loop that reports progress stops on Ctrl-C (core/cancel.h)
  done_ += count;
  if (out_ == nullptr) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < std::chrono::seconds(1)) return;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || now - last_print_ < std::chrono::milliseconds(500)) return;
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
  *out_ << fmt::format("\r{}: {}/{} ({:.0f}/s, {:.1f} s{}){}", label_, done, total_, rate, seconds,
                       left, final_line ? "\n" : "")
        << std::flush;
  printed_ = true;
}

}  // namespace posebench
