#include "cli/progress.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <sys/ioctl.h>
#include <unistd.h>

namespace dqlcs::cli {
namespace {

std::string duration_text(double s) {
  if (s < 60) return fmt::format("{:.0f} s", s);
  if (s < 3600) return fmt::format("{:.0f} min {:02.0f} s", std::floor(s / 60), std::fmod(s, 60));
  return fmt::format("{:.0f} h {:02.0f} min", std::floor(s / 3600), std::fmod(s / 60, 60));
}

std::size_t terminal_width() {
  winsize w{};
  if (::ioctl(::fileno(stderr), TIOCGWINSZ, &w) == 0 && w.ws_col >= 20) return w.ws_col;
  return 80;
}

} // namespace

Progress::Progress(std::uint32_t total, std::uint32_t first, bool quiet)
    : total_(total), first_(first), quiet_(quiet), tty_(::isatty(::fileno(stderr)) != 0), start_(Clock::now()),
      drawn_(start_) {}

void Progress::update(std::uint32_t trial, std::uint32_t goals, std::string_view last, std::uint32_t cycles) {
  if (quiet_) return;
  const auto now = Clock::now();
  const bool end = trial == total_;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? (trial - first_) / elapsed : 0.0;
  const std::string left = rate > 0.0 ? duration_text((total_ - trial) / rate) : "?";
  if (!tty_) {
    const std::uint32_t step = std::max<std::uint32_t>(1, total_ / 10);
    if (trial % step == 0 || end)
      std::cerr << fmt::format("trial {}/{} ({:.0f}%): {:.0f} trials/s, {} left, {} goals so far\n", trial, total_,
                               100.0 * trial / total_, rate, left, goals);
    return;
  }
  if (!end && now - drawn_ < std::chrono::milliseconds(100)) return;
  drawn_ = now;
  const std::size_t width = terminal_width();
  std::string text = fmt::format(" {}/{} {:3.0f}%  {:.0f} trials/s  {} left  goals {}  last: {} in {} cycles", trial,
                                 total_, 100.0 * trial / total_, rate, left, goals, last, cycles);
  // A bar in what room is left, at least 10 wide; the line never reaches the last column.
  const std::size_t room = width - 1;
  if (text.size() + 12 <= room) {
    const std::size_t bar = std::min<std::size_t>(30, room - text.size() - 2);
    const auto filled = static_cast<std::size_t>(static_cast<double>(bar) * trial / total_);
    text = "[" + std::string(filled, '#') + std::string(bar - filled, ' ') + "]" + text;
  }
  if (text.size() > room) text.resize(room);
  std::cerr << '\r' << text << std::string(room - text.size(), ' ') << (end ? "\n" : "") << std::flush;
}

} // namespace dqlcs::cli
