#include "cache/content_hash.hpp"

#include <gtest/gtest.h>
#include <xxhash.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <set>
#include <vector>

#include "test_support.hpp"

namespace pipegrasp::cache {
namespace {

TEST(ContentHash, DigestIs32LowercaseHexAndDeterministic) {
  const std::string a = ContentHasher().add_string("pipe").add_double(0.5).hex_digest();
  const std::string b = ContentHasher().add_string("pipe").add_double(0.5).hex_digest();
  EXPECT_EQ(a, b);
  EXPECT_TRUE(is_digest(a)) << a;
  EXPECT_EQ(a.size(), kDigestHexLength);
  EXPECT_FALSE(is_digest("0123456789ABCDEF0123456789abcdef"));
  EXPECT_FALSE(is_digest("0123456789abcdef"));
}

TEST(ContentHash, DigestMatchesXxh3OfTheDocumentedEncoding) {
  // The serialisation is part of every stored key; pin it so a refactor cannot change it.
  // Empty hasher = XXH3-128 of no bytes.
  EXPECT_EQ(ContentHasher().hex_digest(), "99aa06d3014798d86001c324468d497f");
  // add_string("abc") = tag 's', length 3 as 8 little-endian bytes, the bytes.
  const unsigned char encoding[] = {'s', 3, 0, 0, 0, 0, 0, 0, 0, 'a', 'b', 'c'};
  XXH128_canonical_t canonical;
  XXH128_canonicalFromHash(&canonical, XXH3_128bits(encoding, sizeof encoding));
  std::string expected;
  for (const unsigned char byte : canonical.digest) {
    static constexpr char kHex[] = "0123456789abcdef";
    expected += kHex[byte >> 4];
    expected += kHex[byte & 0xF];
  }
  EXPECT_EQ(ContentHasher().add_string("abc").hex_digest(), expected);
}

TEST(ContentHash, FieldBoundariesMatter) {
  EXPECT_NE(ContentHasher().add_string("ab").add_string("c").hex_digest(),
            ContentHasher().add_string("a").add_string("bc").hex_digest());
  EXPECT_NE(ContentHasher().add_string("abc").hex_digest(),
            ContentHasher().add_string("ab").add_string("c").hex_digest());
  EXPECT_NE(ContentHasher().add_string("").hex_digest(), ContentHasher().hex_digest());
  EXPECT_NE(ContentHasher().add_bytes("ab").add_bytes("c").hex_digest(),
            ContentHasher().add_bytes("a").add_bytes("bc").hex_digest());
}

TEST(ContentHash, TypesAreTagged) {
  EXPECT_NE(ContentHasher().add_string("x").hex_digest(),
            ContentHasher().add_bytes("x").hex_digest());
  EXPECT_NE(ContentHasher().add_string("x").hex_digest(),
            ContentHasher().add_label("x").hex_digest());
  EXPECT_NE(ContentHasher().add_int(1).hex_digest(), ContentHasher().add_uint(1).hex_digest());
  EXPECT_NE(ContentHasher().add_int(0).hex_digest(), ContentHasher().add_double(0.0).hex_digest());
  const std::vector<double> two = {1.0, 2.0};
  EXPECT_NE(ContentHasher().add_doubles(two).hex_digest(),
            ContentHasher().add_double(1.0).add_double(2.0).hex_digest());
  EXPECT_NE(ContentHasher().add_bool(false).hex_digest(),
            ContentHasher().add_bool(true).hex_digest());
}

TEST(ContentHash, SignedZeroDiffers) {
  EXPECT_NE(ContentHasher().add_double(0.0).hex_digest(),
            ContentHasher().add_double(-0.0).hex_digest());
}

TEST(ContentHash, EveryBitOfADoubleMatters) {
  for (const double base : {1.0, -3.25e-7, 0.0, 6.02e23}) {
    std::set<std::string> digests{ContentHasher().add_double(base).hex_digest()};
    const auto bits = std::bit_cast<std::uint64_t>(base);
    for (int bit = 0; bit < 64; ++bit) {
      const double flipped = std::bit_cast<double>(bits ^ (std::uint64_t{1} << bit));
      digests.insert(ContentHasher().add_double(flipped).hex_digest());
    }
    EXPECT_EQ(digests.size(), 65u) << "base " << base;
  }
}

TEST(ContentHash, EveryBitOfADoubleInASequenceMatters) {
  std::vector<double> values = {0.1, 0.2, 0.3};
  std::set<std::string> digests{ContentHasher().add_doubles(values).hex_digest()};
  for (std::size_t i = 0; i < values.size(); ++i) {
    for (int bit = 0; bit < 64; ++bit) {
      auto changed = values;
      changed[i] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(values[i]) ^
                                         (std::uint64_t{1} << bit));
      digests.insert(ContentHasher().add_doubles(changed).hex_digest());
    }
  }
  EXPECT_EQ(digests.size(), 1u + 3u * 64u);
}

TEST(ContentHash, FileContentsNotPathAreHashed) {
  const auto dir = testing::scratch_dir("ContentHash.File");
  std::ofstream(dir / "a.urdf") << "<robot name=\"r\"/>";
  std::ofstream(dir / "b.urdf") << "<robot name=\"r\"/>";
  std::ofstream(dir / "c.urdf") << "<robot name=\"s\"/>";
  const auto digest = [](const std::filesystem::path& p) {
    return ContentHasher().add_file(p).hex_digest();
  };
  EXPECT_EQ(digest(dir / "a.urdf"), digest(dir / "b.urdf"));
  EXPECT_NE(digest(dir / "a.urdf"), digest(dir / "c.urdf"));
  EXPECT_EQ(digest(dir / "a.urdf"), ContentHasher().add_file(dir / "a.urdf").hex_digest());
  ContentHasher h;
  h.add_string("before");
  const std::string before = h.hex_digest();
  EXPECT_THROW(h.add_file(dir / "missing.urdf"), std::runtime_error);
  EXPECT_EQ(h.hex_digest(), before) << "a failed add_file must leave the hasher unchanged";
  // Larger than one read chunk.
  std::ofstream(dir / "mesh.stl", std::ios::binary) << std::string(200000, 'm');
  EXPECT_EQ(ContentHasher().add_file(dir / "mesh.stl").hex_digest(),
            ContentHasher().add_file(dir / "mesh.stl").hex_digest());
  std::ofstream(dir / "mesh2.stl", std::ios::binary) << std::string(199999, 'm') << 'n';
  EXPECT_NE(ContentHasher().add_file(dir / "mesh.stl").hex_digest(),
            ContentHasher().add_file(dir / "mesh2.stl").hex_digest());
}

TEST(ContentHash, CopiesAreIndependentAndDigestIsRepeatable) {
  ContentHasher h;
  h.add_label("robot").add_string("kr6");
  ContentHasher copy = h;
  copy.add_double(1.0);
  EXPECT_EQ(h.hex_digest(), ContentHasher().add_label("robot").add_string("kr6").hex_digest());
  EXPECT_EQ(h.hex_digest(), h.hex_digest());
  EXPECT_NE(copy.hex_digest(), h.hex_digest());
  EXPECT_NE(ContentHasher().add_digest(h).hex_digest(), h.hex_digest());
}

}  // namespace
}  // namespace pipegrasp::cache
