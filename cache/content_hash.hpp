#pragma once
// Content hashes for cache keys.
//
// A cache key must change whenever anything a cached result depends on changes, and must not
// change otherwise. ContentHasher therefore hashes a canonical serialisation of typed fields
// rather than ad-hoc concatenations: every field is written as a one-byte type tag, its length
// as a 64-bit little-endian integer, and its payload. Because of the tag and the length, field
// boundaries are part of the hash ("ab","c" and "a","bc" differ), a string never collides with
// a blob or a number of the same bytes, and an empty field still counts.
//
// Doubles are hashed as their exact IEEE-754 bit pattern (little-endian), with no rounding or
// normalisation: -0.0 and 0.0 differ, distinct NaN payloads differ, and a value that differs in
// its last bit gives another key. That is the right rule for a memo whose results must be
// bit-identical to a fresh computation; callers that want tolerance must quantise first.
//
// The digest is XXH3-128 of the serialisation, printed as 32 lowercase hex digits in XXH3's
// canonical (big-endian) byte order. XXH3 is not a cryptographic hash: keys are protected
// against accidental collisions (2^-64 birthday bound at 2^32 contexts), not against an
// adversary who crafts inputs.
//
// Use it by adding, in a fixed order, everything the result depends on; labels (add_label)
// make the order self-describing and guard against two fields being swapped silently when code
// changes. File contents, not paths, go into the hash (add_file), so moving a robot model does
// not invalidate the cache and editing it does.
//
// Thread-safety: a ContentHasher is a plain value; use one per thread.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>

namespace pipegrasp::cache {

/// Number of hex digits in a digest (and in a context key of the MemoStore).
inline constexpr std::size_t kDigestHexLength = 32;

/// True when `text` has the form of a digest: exactly 32 lowercase hex digits.
bool is_digest(std::string_view text) noexcept;

class ContentHasher {
 public:
  ContentHasher();
  ~ContentHasher();
  ContentHasher(const ContentHasher& other);
  ContentHasher& operator=(const ContentHasher& other);
  ContentHasher(ContentHasher&&) noexcept;
  ContentHasher& operator=(ContentHasher&&) noexcept;

  /// A field name. It is hashed like a string but with its own tag, so a label never equals a
  /// string value; it documents the serialisation and pins the order of fields.
  ContentHasher& add_label(std::string_view name);
  /// A text value (UTF-8 or any bytes), hashed byte for byte.
  ContentHasher& add_string(std::string_view value);
  /// A byte blob, e.g. a file's contents read by the caller.
  ContentHasher& add_bytes(std::span<const std::byte> value);
  ContentHasher& add_bytes(std::string_view value);
  /// The contents of a file (not its path), read in chunks. Throws std::runtime_error naming
  /// the file when it cannot be read (or changes size while read); the hasher is then as it
  /// was before the call.
  ContentHasher& add_file(const std::filesystem::path& file);
  /// A signed or unsigned integer, as 8 little-endian bytes. add_int(1) and add_uint(1) differ.
  ContentHasher& add_int(std::int64_t value);
  ContentHasher& add_uint(std::uint64_t value);
  ContentHasher& add_bool(bool value);
  /// A double as its exact bit pattern (see the file comment).
  ContentHasher& add_double(double value);
  /// A sequence of doubles as one field: its length is the element count and each element is
  /// its bit pattern. Equal to no sequence of add_double calls.
  ContentHasher& add_doubles(std::span<const double> values);
  /// A hasher's digest, as a nested field. Lets a key be composed of sub-keys computed once
  /// (e.g. the robot's hash reused across orders).
  ContentHasher& add_digest(const ContentHasher& part);

  /// The XXH3-128 digest of everything added so far, as 32 lowercase hex digits. The hasher
  /// stays usable: more fields may be added and digested again.
  std::string hex_digest() const;

 private:
  void field(char tag, std::uint64_t length, const void* payload, std::size_t payload_size);

  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace pipegrasp::cache
