// SHA-256 (FIPS 180-4) of a run's files, for the manifest (docs/contract.md "Outputs land whole"):
// a reader checks each file against it, and a later run removes an earlier run's file only while
// it still has the checksum that run recorded.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace gearopt::report {

class Sha256 {
 public:
  Sha256();
  void update(std::string_view bytes);
  // The digest as 64 lowercase hex digits; the object is spent afterwards.
  std::string hex();

 private:
  void block(const unsigned char* data);
  std::array<std::uint32_t, 8> state_;
  std::array<unsigned char, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes
};

std::string sha256Hex(std::string_view bytes);

}  // namespace gearopt::report
