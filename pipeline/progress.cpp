#include "progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace pipegrasp::cli {
namespace {

bool is_continuation(char c) { return (static_cast<unsigned char>(c) & 0xc0u) == 0x80u; }

std::size_t code_points(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += is_continuation(c) ? 0 : 1;
  return n;
}

// The byte offset after the first `columns` code points of `text`.
std::size_t prefix_bytes(const std::string& text, std::size_t columns) {
  std::size_t n = 0;
  for (std::size_t at = 0; at < text.size(); ++at) {
    if (is_continuation(text[at])) continue;
    if (n == columns) return at;
    ++n;
  }
  return text.size();
}

}  // namespace

std::string format_seconds(double seconds) {
  char text[32];
  if (seconds < 60) std::snprintf(text, sizeof text, "%.1fs", seconds);
  else std::snprintf(text, sizeof text, "%dm%02ds", static_cast<int>(seconds) / 60, static_cast<int>(seconds) % 60);
  return text;
}

int terminal_width(int fd) {
  winsize size{};
  if (::ioctl(fd, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
  if (const char* columns = std::getenv("COLUMNS")) {
    const int value = std::atoi(columns);
    if (value > 0) return value;
  }
  return 80;
}

std::string cut_to_width(const std::string& text, int columns) {
  if (columns < 1) return std::string();
  if (code_points(text) <= static_cast<std::size_t>(columns)) return text;
  return text.substr(0, prefix_bytes(text, static_cast<std::size_t>(columns - 1))) + "\u2026";
}

std::string cut_front_to_width(const std::string& text, int columns) {
  const std::size_t n = code_points(text);
  if (columns < 1) return std::string();
  if (n <= static_cast<std::size_t>(columns)) return text;
  return "\u2026" + text.substr(prefix_bytes(text, n - static_cast<std::size_t>(columns - 1)));
}

// std::cerr's buffer while the block is up: whole lines go above it.
class BatchProgress::Router : public std::streambuf {
 public:
  explicit Router(BatchProgress& progress) : progress_(progress) {}
  ~Router() override { flush_partial(); }
  void flush_partial() {
    std::lock_guard lock(progress_.mutex_);
    if (!pending_.empty()) progress_.print_above(pending_);
    pending_.clear();
  }

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    xsputn(&ch, 1);
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    std::lock_guard lock(progress_.mutex_);
    for (std::streamsize i = 0; i < n; ++i) {
      if (s[i] != '\n') {
        pending_.push_back(s[i]);
        continue;
      }
      progress_.print_above(pending_);
      pending_.clear();
    }
    return n;
  }

 private:
  BatchProgress& progress_;
  std::string pending_;
};

BatchProgress::BatchProgress(std::size_t total, std::streambuf* out, bool terminal, std::function<int()> width)
    : out_(out), terminal_(terminal), width_(std::move(width)), total_(total), started_(Clock::now()) {}

BatchProgress BatchProgress::for_stderr(std::size_t total) {
  return BatchProgress(total, std::cerr.rdbuf(), ::isatty(2) == 1, [] { return terminal_width(2); });
}

BatchProgress::~BatchProgress() {
  if (captured_ != nullptr) {
    router_->flush_partial();
    captured_->rdbuf(captured_buf_);
  }
}

void BatchProgress::capture(std::ostream& stream) {
  if (!terminal_ || captured_ != nullptr) return;
  router_ = std::make_unique<Router>(*this);
  captured_ = &stream;
  captured_buf_ = stream.rdbuf(router_.get());
}

void BatchProgress::begin(std::size_t slot, const std::string& name) {
  std::lock_guard lock(mutex_);
  running_[slot] = {name, 0};
  if (!terminal_) return;
  erase();
  draw();
}

void BatchProgress::evaluations(std::size_t slot, std::uint64_t count) {
  std::lock_guard lock(mutex_);
  running_[slot].second = count;
  if (!terminal_ || Clock::now() - last_draw_ < std::chrono::milliseconds(100)) return;
  erase();
  draw();
}

void BatchProgress::end(std::size_t slot, const std::string& line) {
  std::lock_guard lock(mutex_);
  running_.erase(slot);
  ++done_;
  const std::string text = "[" + std::to_string(done_) + "/" + std::to_string(total_) + "] " + line;
  if (terminal_) {
    print_above(text);
    return;
  }
  const std::string plain = text + "\n";
  out_->sputn(plain.data(), static_cast<std::streamsize>(plain.size()));
  out_->pubsync();
}

void BatchProgress::finish() {
  std::lock_guard lock(mutex_);
  if (!terminal_ || finished_) return;
  finished_ = true;
  erase();
  const std::string text = cut_to_width(bar_line(), columns()) + "\n";
  out_->sputn(text.data(), static_cast<std::streamsize>(text.size()));
  out_->pubsync();
}

int BatchProgress::columns() const {
  // One column short of the width: a line that fills the last column leaves the cursor in
  // some terminals' pending-wrap state.
  return std::max(1, width_() - 1);
}

void BatchProgress::print_above(const std::string& text) {
  erase();
  const auto width = static_cast<std::size_t>(columns());
  std::string folded;
  std::size_t at = 0;
  do {
    const std::string rest = text.substr(at);
    const std::size_t take = prefix_bytes(rest, width);
    folded += rest.substr(0, take) + "\n";
    at += take;
  } while (at < text.size());
  out_->sputn(folded.data(), static_cast<std::streamsize>(folded.size()));
  if (!finished_) draw();
}

void BatchProgress::erase() {
  if (drawn_lines_ == 0) return;
  std::string text = "\r";
  if (drawn_lines_ > 1) text += "\033[" + std::to_string(drawn_lines_ - 1) + "A";
  text += "\033[J";
  out_->sputn(text.data(), static_cast<std::streamsize>(text.size()));
  drawn_lines_ = 0;
}

std::string BatchProgress::bar_line() const {
  constexpr std::size_t kBar = 20;
  const std::size_t filled = total_ == 0 ? kBar : kBar * done_ / total_;
  const double elapsed = std::chrono::duration<double>(Clock::now() - started_).count();
  std::ostringstream line;
  line << '[' << std::string(filled, '#') << std::string(kBar - filled, '.') << "] " << done_ << '/' << total_
       << "  elapsed " << format_seconds(elapsed) << "  ETA ";
  if (done_ == 0) line << '?';
  else line << format_seconds(elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_));
  return line.str();
}

void BatchProgress::draw() {
  const int width = columns();
  std::string text;
  for (const auto& [slot, order] : running_) {
    // A long name loses its beginning: its end tells the files of a directory apart.
    const std::string count = " (" + std::to_string(order.second) + " evaluations)";
    const int room = width - 2 - static_cast<int>(code_points(count));
    text += cut_to_width("  " + cut_front_to_width(order.first, std::max(room, 1)) + count, width) + "\n";
  }
  text += cut_to_width(bar_line(), width);
  out_->sputn(text.data(), static_cast<std::streamsize>(text.size()));
  out_->pubsync();
  drawn_lines_ = static_cast<int>(running_.size()) + 1;
  last_draw_ = Clock::now();
}

}  // namespace pipegrasp::cli
