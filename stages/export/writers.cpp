#include "export/detail/writers.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

namespace pipegrasp::exporter {

namespace detail {

std::string fixed(double value, int decimals) {
  std::array<char, 128> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value,
                                    std::chars_format::fixed, decimals);
  if (result.ec != std::errc())
    throw ExportError("cannot format the number " + std::to_string(value));
  std::string text(buffer.data(), result.ptr);
  if (text.front() == '-' && text.find_first_not_of("-0.") == std::string::npos) text.erase(0, 1);
  return text;
}

int percent(double fraction, int low, int high) {
  return std::clamp(static_cast<int>(std::lround(100.0 * fraction)), low, high);
}

double degrees(double rad) noexcept { return rad * (180.0 / std::numbers::pi); }

}  // namespace detail

}  // namespace pipegrasp::exporter
