#pragma once
// Batch progress on stderr.
//
// On a terminal a status block stays on the last lines: one line per running order (its file,
// losing its beginning when too long, and its evaluations so far) and the bar (orders done, elapsed time, estimate). Each line is cut
// to the terminal's width less one column (TIOCGWINSZ, else $COLUMNS, else 80), so that
// nothing ever wraps and the block can be redrawn in place. What is written to std::cerr
// meanwhile (warnings) and one line per finished order (file, status, grasp, counts, time)
// print above the block and stay, folded at the same width. Elsewhere (a file, a pipe) one
// plain line per finished order and no control codes.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
#include <streambuf>
#include <string>
#include <vector>

namespace pipegrasp::cli {

/// "12.3s" below a minute, "4m05s" above.
std::string format_seconds(double seconds);

/// The width of the terminal on file descriptor `fd`: TIOCGWINSZ, else $COLUMNS, else 80.
int terminal_width(int fd);

/// `text` cut to at most `columns` characters (UTF-8 code points), "…" marking a cut: at the
/// end, or at the front.
std::string cut_to_width(const std::string& text, int columns);
std::string cut_front_to_width(const std::string& text, int columns);

class BatchProgress {
 public:
  /// Writes to `out`; `terminal` selects the live block, `width` the terminal's columns
  /// (asked before every redraw, so that a resized terminal is followed).
  BatchProgress(std::size_t total, std::streambuf* out, bool terminal, std::function<int()> width);
  /// Progress for the process's stderr, and on a terminal std::cerr routed above the block.
  static BatchProgress for_stderr(std::size_t total);
  ~BatchProgress();
  BatchProgress(const BatchProgress&) = delete;
  BatchProgress& operator=(const BatchProgress&) = delete;

  /// Routes everything written to `stream` above the block (terminal only) until destruction.
  void capture(std::ostream& stream);

  void begin(std::size_t slot, const std::string& name);
  void evaluations(std::size_t slot, std::uint64_t count);
  /// The order in `slot` ended: its line, after "[done/total] ".
  void end(std::size_t slot, const std::string& line);
  /// Leaves the final bar as a line of its own.
  void finish();

 private:
  class Router;
  using Clock = std::chrono::steady_clock;
  void print_above(const std::string& text);  // mutex held
  void erase();                                // mutex held
  void draw();                                 // mutex held
  std::string bar_line() const;
  int columns() const;

  std::mutex mutex_;
  std::streambuf* out_;
  bool terminal_;
  std::function<int()> width_;
  std::size_t total_, done_ = 0;
  bool finished_ = false;
  int drawn_lines_ = 0;
  Clock::time_point started_, last_draw_{};
  std::map<std::size_t, std::pair<std::string, std::uint64_t>> running_;
  std::ostream* captured_ = nullptr;
  std::streambuf* captured_buf_ = nullptr;
  std::unique_ptr<Router> router_;
};

}  // namespace pipegrasp::cli
