#include "soilbin/core/sha256.h"

#include <gtest/gtest.h>

#include <string>

#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin {
namespace {

// FIPS 180-4 example messages (NIST CSRC "SHA256.pdf", "SHA2_Additional.pdf") and the empty string.
TEST(Sha256Test, NistShortMessages) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(
      Sha256Hex("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnop"
                "qklmnopqrlmnopqrsmnopqrstnopqrstu"),
      "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1");
}

TEST(Sha256Test, NistOneMillionA) {
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

// SHA2_Additional.pdf: 55 and 56 bytes straddle the padding boundary (the length no longer fits in
// the first block), 1000 bytes of 0x00 and 0x41 span several blocks.
TEST(Sha256Test, NistPaddingBoundaries) {
  EXPECT_EQ(Sha256Hex(std::string(55, '\0')),
            "02779466cdec163811d078815c633f21901413081449002f24aa3e80f0b88ef7");
  EXPECT_EQ(Sha256Hex(std::string(56, '\0')),
            "d4817aa5497628e7c77e6b606107042bbba3130888c5f47a375e6179be789fbb");
  EXPECT_EQ(Sha256Hex(std::string(1000, '\0')),
            "541b3e9daa09b20bf85fa273e5cbd3e80185aa4ec298e765db87742b70138a53");
  EXPECT_EQ(Sha256Hex(std::string(1000, 'A')),
            "c2e686823489ced2017f6059b8b239318b6364f6dcd835d0a519105a1eadd6e4");
}

TEST(Sha256Test, IncrementalUpdatesInAnyChunkingGiveTheSameDigest) {
  const std::string message = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  for (std::size_t chunk : {1u, 3u, 7u, 55u, 64u}) {
    Sha256 h;
    for (std::size_t i = 0; i < message.size(); i += chunk)
      h.Update(std::string_view(message).substr(i, chunk));
    EXPECT_EQ(DigestToHex(h.Finish()),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1")
        << "chunk " << chunk;
  }
  Sha256 h;
  h.Update("junk");
  h.Finish();
  h.Reset();
  h.Update("abc");
  EXPECT_EQ(DigestToHex(h.Finish()),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(Sha256Test, FileDigestMatchesCoreutils) {
  testing::ScratchDir dir;
  // 200 000 bytes: several 64 KiB read blocks, with a partial last one.
  std::string contents;
  for (int i = 0; i < 200000; ++i) contents.push_back(static_cast<char>((i * 131 + 7) % 256));
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "log.bin", contents));
  const auto digest = Sha256File(dir / "log.bin");
  ASSERT_TRUE(digest.ok()) << digest.status().ToString();
  EXPECT_EQ(*digest, Sha256Hex(contents));
  std::string output;
  ASSERT_EQ(testing::RunCommand("sha256sum '" + (dir / "log.bin").string() + "'", &output), 0)
      << output;
  EXPECT_EQ(output.substr(0, 64), *digest);
}

TEST(Sha256Test, MissingFileAndDirectoryAreReported) {
  testing::ScratchDir dir;
  const auto missing = Sha256File(dir / "absent.csv");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_NE(missing.status().message().find("absent.csv: no such file"), std::string::npos);
  const auto folder = Sha256File(dir.path());
  ASSERT_FALSE(folder.ok());
  EXPECT_NE(folder.status().message().find("is a directory"), std::string::npos);
}

TEST(Sha256Test, RecognisesHexDigests) {
  EXPECT_TRUE(IsSha256Hex(Sha256Hex("abc")));
  EXPECT_FALSE(IsSha256Hex("abc"));
  EXPECT_FALSE(IsSha256Hex(std::string(64, 'A')));
  // 63 hex digits and a 'g' (append, not operator+: g++ 12's -Warray-bounds misfires on the
  // inlined operator+ here when the standard headers come from a precompiled header).
  EXPECT_FALSE(IsSha256Hex(std::string(63, 'a').append("g")));
}

}  // namespace
}  // namespace soilbin
