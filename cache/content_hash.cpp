#include "cache/content_hash.hpp"

#include <xxhash.h>

#include <array>
#include <bit>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace pipegrasp::cache {
namespace {

// Field tags. They are part of every key ever written: never renumber them.
constexpr char kTagLabel = 'L';
constexpr char kTagString = 's';
constexpr char kTagBytes = 'b';
constexpr char kTagFile = 'f';
constexpr char kTagInt = 'i';
constexpr char kTagUint = 'u';
constexpr char kTagBool = 'B';
constexpr char kTagDouble = 'd';
constexpr char kTagDoubles = 'D';
constexpr char kTagDigest = 'h';

std::array<unsigned char, 8> little_endian(std::uint64_t value) {
  std::array<unsigned char, 8> bytes{};
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    bytes[i] = static_cast<unsigned char>(value >> (8 * i));
  }
  return bytes;
}

}  // namespace

bool is_digest(std::string_view text) noexcept {
  if (text.size() != kDigestHexLength) return false;
  for (const char c : text) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

struct ContentHasher::State {
  struct FreeState {
    void operator()(XXH3_state_t* s) const noexcept { XXH3_freeState(s); }
  };
  std::unique_ptr<XXH3_state_t, FreeState> xxh;

  State() : xxh(XXH3_createState()) {
    if (!xxh) throw std::bad_alloc();
    XXH3_128bits_reset(xxh.get());
  }
  State(const State& other) : xxh(XXH3_createState()) {
    if (!xxh) throw std::bad_alloc();
    XXH3_copyState(xxh.get(), other.xxh.get());
  }
};

ContentHasher::ContentHasher() : state_(std::make_unique<State>()) {}
ContentHasher::~ContentHasher() = default;
ContentHasher::ContentHasher(const ContentHasher& other)
    : state_(std::make_unique<State>(*other.state_)) {}
ContentHasher& ContentHasher::operator=(const ContentHasher& other) {
  if (this != &other) state_ = std::make_unique<State>(*other.state_);
  return *this;
}
ContentHasher::ContentHasher(ContentHasher&&) noexcept = default;
ContentHasher& ContentHasher::operator=(ContentHasher&&) noexcept = default;

void ContentHasher::field(char tag, std::uint64_t length, const void* payload,
                          std::size_t payload_size) {
  XXH3_state_t* s = state_->xxh.get();
  XXH3_128bits_update(s, &tag, 1);
  const auto length_bytes = little_endian(length);
  XXH3_128bits_update(s, length_bytes.data(), length_bytes.size());
  if (payload_size > 0) XXH3_128bits_update(s, payload, payload_size);
}

ContentHasher& ContentHasher::add_label(std::string_view name) {
  field(kTagLabel, name.size(), name.data(), name.size());
  return *this;
}

ContentHasher& ContentHasher::add_string(std::string_view value) {
  field(kTagString, value.size(), value.data(), value.size());
  return *this;
}

ContentHasher& ContentHasher::add_bytes(std::span<const std::byte> value) {
  field(kTagBytes, value.size(), value.data(), value.size());
  return *this;
}

ContentHasher& ContentHasher::add_bytes(std::string_view value) {
  field(kTagBytes, value.size(), value.data(), value.size());
  return *this;
}

ContentHasher& ContentHasher::add_file(const std::filesystem::path& file) {
  // Streamed in chunks so that large meshes are never held in memory; the length prefix comes
  // from the file size, and a file that changes size while being read is an error rather than
  // a key for contents that never existed.
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  std::ifstream in(file, std::ios::binary);
  if (ec || !in) throw std::runtime_error("cannot read " + file.string() + " to hash its contents");
  // Hashed into a copy that replaces the state only on success: a failed read leaves the
  // hasher as it was (strong guarantee), never holding half a field.
  State work(*state_);
  XXH3_state_t* s = work.xxh.get();
  const char tag = kTagFile;
  XXH3_128bits_update(s, &tag, 1);
  const auto length_bytes = little_endian(size);
  XXH3_128bits_update(s, length_bytes.data(), length_bytes.size());
  std::vector<char> chunk(1 << 16);
  std::uintmax_t total = 0;
  while (in) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    const auto got = static_cast<std::size_t>(in.gcount());
    if (got > 0) XXH3_128bits_update(s, chunk.data(), got);
    total += got;
  }
  if (in.bad() || total != size) {
    throw std::runtime_error("error while reading " + file.string() + " to hash its contents");
  }
  std::swap(state_->xxh, work.xxh);
  return *this;
}

ContentHasher& ContentHasher::add_int(std::int64_t value) {
  const auto bytes = little_endian(static_cast<std::uint64_t>(value));
  field(kTagInt, bytes.size(), bytes.data(), bytes.size());
  return *this;
}

ContentHasher& ContentHasher::add_uint(std::uint64_t value) {
  const auto bytes = little_endian(value);
  field(kTagUint, bytes.size(), bytes.data(), bytes.size());
  return *this;
}

ContentHasher& ContentHasher::add_bool(bool value) {
  const unsigned char byte = value ? 1 : 0;
  field(kTagBool, 1, &byte, 1);
  return *this;
}

ContentHasher& ContentHasher::add_double(double value) {
  const auto bytes = little_endian(std::bit_cast<std::uint64_t>(value));
  field(kTagDouble, bytes.size(), bytes.data(), bytes.size());
  return *this;
}

ContentHasher& ContentHasher::add_doubles(std::span<const double> values) {
  std::vector<unsigned char> payload;
  payload.reserve(values.size() * 8);
  for (const double v : values) {
    const auto bytes = little_endian(std::bit_cast<std::uint64_t>(v));
    payload.insert(payload.end(), bytes.begin(), bytes.end());
  }
  field(kTagDoubles, values.size(), payload.data(), payload.size());
  return *this;
}

ContentHasher& ContentHasher::add_digest(const ContentHasher& part) {
  const std::string hex = part.hex_digest();
  field(kTagDigest, hex.size(), hex.data(), hex.size());
  return *this;
}

std::string ContentHasher::hex_digest() const {
  XXH128_canonical_t canonical;
  XXH128_canonicalFromHash(&canonical, XXH3_128bits_digest(state_->xxh.get()));
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  hex.reserve(kDigestHexLength);
  for (const unsigned char byte : canonical.digest) {
    hex.push_back(kHex[byte >> 4]);
    hex.push_back(kHex[byte & 0xF]);
  }
  return hex;
}

}  // namespace pipegrasp::cache
