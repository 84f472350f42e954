#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace tractor_coop {

/// The 32-byte pre-shared secret both tractors of a pair hold; it keys the HMAC-SHA256 of every
/// link packet. Wiped from memory when destroyed.
class PairingKey {
 public:
  static constexpr std::size_t kSize = 32;
  using Bytes = std::array<std::uint8_t, kSize>;

  explicit PairingKey(const Bytes& bytes);
  PairingKey(const PairingKey& other);
  PairingKey& operator=(const PairingKey& other);
  ~PairingKey();

  /// Reads a key file: exactly 32 raw bytes, a regular file that neither group nor others may read
  /// or write (0600 or 0400). Any other case is an InvalidInput naming the file.
  static PairingKey fromFile(const std::string& path);
  /// A fresh key from the OS random source (libsodium randombytes).
  static PairingKey generate();

  /// Writes the key to a new file with mode 0600. Refuses to replace an existing file unless
  /// `overwrite`; errors are InvalidInput naming the file.
  void writeFile(const std::string& path, bool overwrite) const;

  const Bytes& bytes() const { return bytes_; }

 private:
  Bytes bytes_{};
};

/// Calls sodium_init() once; throws std::runtime_error if libsodium cannot start.
void ensureSodium();

}  // namespace tractor_coop
