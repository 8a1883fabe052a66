#pragma once
// A sink for the canonical serialisation of a cache key's fields. The stages that own a kind of
// settings say, in one function beside them, which fields a result depends on and in which
// labelled order (e.g. evaluate::write_key); the memo cache turns what they write into a content
// hash. Stages thus define their keys without knowing the cache, and the cache hashes fields it
// does not know. Doubles go in as their exact values: a key changes with the last bit.

#include <cstdint>
#include <span>
#include <string_view>

namespace pipegrasp {

class KeyWriter {
 public:
  virtual ~KeyWriter() = default;
  /// A field's name: documents the serialisation and pins the order of fields.
  virtual void label(std::string_view name) = 0;
  virtual void text(std::string_view value) = 0;
  virtual void integer(std::int64_t value) = 0;
  virtual void count(std::uint64_t value) = 0;
  virtual void boolean(bool value) = 0;
  virtual void real(double value) = 0;
  /// A sequence of doubles as one field.
  virtual void reals(std::span<const double> values) = 0;
};

}  // namespace pipegrasp
