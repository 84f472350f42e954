#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tractor_coop_link/PairingKey.hpp"

namespace tractor_coop {
namespace test {

/// A fresh private directory under /tmp, removed (with its files) at scope exit.
class TempDir {
 public:
  TempDir() {
    char tmpl[] = "/tmp/tractor_coop_link_test.XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() { std::system(("rm -rf '" + path_ + "'").c_str()); }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

/// Writes `bytes` to `path` and sets its mode.
inline void writeBytes(const std::string& path, const std::vector<std::uint8_t>& bytes,
                       mode_t mode) {
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  if (::chmod(path.c_str(), mode) != 0) throw std::runtime_error("chmod failed on " + path);
}

/// A key with every byte equal to `fill` (tests want two different, known keys).
inline PairingKey keyOf(std::uint8_t fill) {
  PairingKey::Bytes b{};
  b.fill(fill);
  return PairingKey(b);
}

}  // namespace test
}  // namespace tractor_coop
