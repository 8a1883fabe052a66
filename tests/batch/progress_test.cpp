// The batch's progress on a terminal, replayed on an emulated 80-column screen: the block stays
// on the last lines, nothing wraps, and messages and finished orders stay above it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "progress.hpp"

namespace pipegrasp::cli {
namespace {

// Just enough of a VT100 for what the progress writes: text, \n (as a terminal with onlcr
// takes it), \r, ESC[nA, ESC[J, ESC[K. Counts every automatic wrap.
struct Screen {
  explicit Screen(std::size_t columns_wide) : width(columns_wide) {}
  std::size_t width;
  std::vector<std::string> rows{std::string()};  // UTF-8 text per row
  std::vector<std::size_t> columns{0};           // code points per row
  std::size_t row = 0, col = 0;
  int wraps = 0;

  void put(const std::string& bytes) {
    for (std::size_t i = 0; i < bytes.size(); ++i) {
      const char c = bytes[i];
      if (c == '\n') {
        newline();
      } else if (c == '\r') {
        col = 0;
      } else if (c == '\033') {
        ASSERT_LT(i + 1, bytes.size());
        ASSERT_EQ(bytes[i + 1], '[');
        std::size_t j = i + 2;
        int n = 0;
        while (std::isdigit(static_cast<unsigned char>(bytes[j]))) n = 10 * n + (bytes[j++] - '0');
        const char command = bytes[j];
        if (command == 'A') {
          row -= std::min<std::size_t>(row, static_cast<std::size_t>(std::max(1, n)));
        } else if (command == 'J') {
          truncate(row, col);
          rows.resize(row + 1);
          columns.resize(row + 1);
        } else if (command == 'K') {
          truncate(row, col);
        } else {
          FAIL() << "unexpected control sequence " << command;
        }
        i = j;
      } else if ((static_cast<unsigned char>(c) & 0xc0u) == 0x80u) {
        rows[row] += c;  // continues the code point before
      } else {
        if (col == width) {
          ++wraps;
          newline();
        }
        ASSERT_GE(static_cast<unsigned char>(c), 0x20u) << "a control character";
        if (col < columns[row]) truncate(row, col);  // overwriting: these tests never need it
        pad(row, col);
        rows[row] += c;
        ++columns[row];
        ++col;
      }
    }
  }
  void newline() {
    ++row;
    col = 0;
    if (row == rows.size()) {
      rows.emplace_back();
      columns.push_back(0);
    }
  }
  void pad(std::size_t r, std::size_t at) {
    while (columns[r] < at) {
      rows[r] += ' ';
      ++columns[r];
    }
  }
  void truncate(std::size_t r, std::size_t at) {
    std::size_t n = 0, bytes = 0;
    for (; bytes < rows[r].size(); ++bytes) {
      if ((static_cast<unsigned char>(rows[r][bytes]) & 0xc0u) == 0x80u) continue;
      if (n == at) break;
      ++n;
    }
    rows[r].resize(bytes);
    columns[r] = std::min(columns[r], at);
  }
  // The rows with text, top to bottom.
  std::vector<std::string> text() const {
    std::vector<std::string> out = rows;
    while (!out.empty() && out.back().empty()) out.pop_back();
    return out;
  }
};

std::string joined(const std::vector<std::string>& rows) {
  std::string all;
  for (const auto& r : rows) all += r + "\n";
  return all;
}

TEST(BatchProgress, KeepsItsBlockBelowTheMessagesWithoutWrapping) {
  std::stringbuf terminal;
  const std::string long_name = "orders/" + std::string(90, 'a') + ".yaml";
  const std::string warning = "pipegrasp: warning: cache write failed, going on without the cache: " + std::string(60, 'w');
  std::ostream messages(std::cerr.rdbuf());
  {
    BatchProgress progress(3, &terminal, true, [] { return 80; });
    progress.capture(messages);
    progress.begin(0, long_name);
    progress.begin(1, "second.yaml");
    messages << "pipegrasp: warning: first\n";
    Screen screen(80);
    screen.put(terminal.str());
    ASSERT_EQ(screen.wraps, 0);
    // The message, then both running orders, then the bar, on the last line.
    std::vector<std::string> rows = screen.text();
    ASSERT_EQ(rows.size(), 4u) << joined(rows);
    EXPECT_EQ(rows[0], "pipegrasp: warning: first");
    EXPECT_EQ(rows[1], "  \u2026" + std::string(55, 'a') + ".yaml (0 evaluations)") << "the long name loses its front";
    EXPECT_EQ(rows[2], "  second.yaml (0 evaluations)");
    EXPECT_EQ(rows[3].rfind("[....................] 0/3", 0), 0u) << rows[3];
    EXPECT_EQ(screen.row, 3u);

    progress.end(0, long_name + ": ok S1:0:0:0 cost 1, 10 evaluations, 0 cache hits, 1.0s");
    messages << warning << '\n';
    progress.begin(2, "third.yaml");
    progress.end(1, "second.yaml: infeasible S1:0:0:0, 10 evaluations, 0 cache hits, 0.5s");
    progress.end(2, "third.yaml: ok S1:0:0:0 cost 2, 10 evaluations, 0 cache hits, 0.2s");
    progress.finish();
  }
  Screen screen(80);
  screen.put(terminal.str());
  EXPECT_EQ(screen.wraps, 0);
  const std::vector<std::string> rows = screen.text();
  for (const auto& r : rows) EXPECT_LE(r.size(), 79u) << r;
  // Nothing overwritten: every message and finished order in full, in order, folded at 79.
  std::string all;
  for (const auto& r : rows) all += r;
  const std::string first = "[1/3] " + long_name + ": ok";
  const std::size_t at_first = all.find(first);
  const std::size_t at_warning = all.find(warning);
  const std::size_t at_second = all.find("[2/3] second.yaml: infeasible");
  const std::size_t at_third = all.find("[3/3] third.yaml: ok");
  EXPECT_EQ(all.find("pipegrasp: warning: first"), 0u) << joined(rows);
  ASSERT_NE(at_first, std::string::npos) << joined(rows);
  ASSERT_NE(at_warning, std::string::npos) << joined(rows);
  EXPECT_LT(at_first, at_warning);
  EXPECT_LT(at_warning, at_second);
  EXPECT_LT(at_second, at_third);
  // No running order is left; the final bar is the last line.
  EXPECT_EQ(rows.back().rfind("[####################] 3/3", 0), 0u) << rows.back();
  EXPECT_EQ(all.find("evaluations)"), std::string::npos);
  // std::cerr's own buffer is back.
  EXPECT_EQ(messages.rdbuf(), std::cerr.rdbuf());
}

TEST(BatchProgress, ElsewhereWritesPlainLines) {
  std::stringbuf file;
  BatchProgress progress(2, &file, false, [] { return 80; });
  std::ostream messages(std::cerr.rdbuf());
  progress.capture(messages);  // not on a terminal: left alone
  EXPECT_EQ(messages.rdbuf(), std::cerr.rdbuf());
  progress.begin(0, "a.yaml");
  progress.evaluations(0, 5);
  progress.end(0, "a.yaml: ok");
  progress.begin(1, "b.yaml");
  progress.end(1, "b.yaml: invalid");
  progress.finish();
  EXPECT_EQ(file.str(), "[1/2] a.yaml: ok\n[2/2] b.yaml: invalid\n");
}

TEST(BatchProgress, CutsToTheWidth) {
  EXPECT_EQ(cut_to_width("abcdef", 6), "abcdef");
  EXPECT_EQ(cut_to_width("abcdef", 5), "abcd\u2026");
  EXPECT_EQ(cut_to_width("\u00e9\u00e9\u00e9\u00e9", 3), "\u00e9\u00e9\u2026");  // code points, not bytes
  EXPECT_EQ(cut_to_width("abc", 0), "");
  EXPECT_EQ(cut_front_to_width("abcdef", 4), "\u2026def");
  EXPECT_EQ(cut_front_to_width("abcdef", 6), "abcdef");
}

}  // namespace
}  // namespace pipegrasp::cli
