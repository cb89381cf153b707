// SHA-256 (FIPS 180-4) of strings and files, for provenance records: every processed output names
// the digest of every input, so a reader can tell whether an archived result still matches the
// files on disk. Digests are written as 64 lowercase hexadecimal characters.
//
// Files are hashed in 64 KiB blocks, so the memory used does not grow with the file.
#ifndef SOILBIN_CORE_SHA256_H_
#define SOILBIN_CORE_SHA256_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "soilbin/core/status.h"

namespace soilbin {

// Incremental SHA-256: Update() any number of times, then Finish() once.
class Sha256 {
 public:
  using Digest = std::array<std::uint8_t, 32>;

  Sha256();
  void Update(const void* data, std::size_t size);
  void Update(std::string_view data) { Update(data.data(), data.size()); }
  // Pads, returns the digest and leaves the object in a state where only Reset() is valid.
  Digest Finish();
  void Reset();

 private:
  void Compress(const std::uint8_t* block);

  std::array<std::uint32_t, 8> state_;
  std::array<std::uint8_t, 64> buffer_;
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
  bool finished_ = false;
};

// 64 lowercase hex characters.
std::string DigestToHex(const Sha256::Digest& digest);

// The SHA-256 of `data`, in hex.
std::string Sha256Hex(std::string_view data);

// The SHA-256 of the bytes of the file at `path`, in hex. The error names the path and the reason.
Result<std::string> Sha256File(const std::filesystem::path& path);

// True when `s` is 64 lowercase hex characters (a well-formed hex digest).
bool IsSha256Hex(std::string_view s);

}  // namespace soilbin

#endif  // SOILBIN_CORE_SHA256_H_
