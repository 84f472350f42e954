#include "tractor_coop_link/PairingKey.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace {

const char* const kKeyName = "pairing key file";

std::string octalMode(mode_t mode) {
  char buf[8];
  std::snprintf(buf, sizeof(buf), "%04o", static_cast<unsigned>(mode & 07777));
  return buf;
}

// Closes the descriptor on every path out of fromFile/writeFile.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

void ensureSodium() {
  // sodium_init() is idempotent but takes a lock; this runs on every tag computation.
  static const bool ok = sodium_init() >= 0;
  if (!ok) throw std::runtime_error("libsodium: sodium_init() failed");
}

PairingKey::PairingKey(const Bytes& bytes) : bytes_(bytes) {}
PairingKey::PairingKey(const PairingKey& other) : bytes_(other.bytes_) {}
PairingKey& PairingKey::operator=(const PairingKey& other) {
  bytes_ = other.bytes_;
  return *this;
}
PairingKey::~PairingKey() { sodium_memzero(bytes_.data(), bytes_.size()); }

PairingKey PairingKey::fromFile(const std::string& path) {
  ensureSodium();
  Fd f;
  // O_NOFOLLOW is not used: a symlink to a 0600 file is fine; the checks below apply to the
  // file actually opened (fstat on the descriptor, so it cannot change between check and read).
  f.fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (f.fd < 0) failInput(kKeyName, path, std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(f.fd, &st) != 0) {
    failInput(kKeyName, path, std::string("cannot stat: ") + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) failInput(kKeyName, path, "is not a regular file");
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    failInput(kKeyName, path,
              "mode " + octalMode(st.st_mode) +
                  " lets group or others access the key; run chmod 600 on it");
  }
  if (st.st_size != static_cast<off_t>(kSize)) {
    failInput(kKeyName, path,
              "holds " + std::to_string(st.st_size) + " bytes; a pairing key is exactly " +
                  std::to_string(kSize) + " raw bytes (make one with tractor_coop_keygen)");
  }
  Bytes bytes{};
  std::size_t got = 0;
  while (got < kSize) {
    const ssize_t n = ::read(f.fd, bytes.data() + got, kSize - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      sodium_memzero(bytes.data(), bytes.size());
      failInput(kKeyName, path, "short read");
    }
    got += static_cast<std::size_t>(n);
  }
  PairingKey key(bytes);
  sodium_memzero(bytes.data(), bytes.size());
  return key;
}

PairingKey PairingKey::generate() {
  ensureSodium();
  Bytes bytes{};
  randombytes_buf(bytes.data(), bytes.size());
  PairingKey key(bytes);
  sodium_memzero(bytes.data(), bytes.size());
  return key;
}

void PairingKey::writeFile(const std::string& path, bool overwrite) const {
  const std::string tmp = path + ".tmp";
  Fd f;
  // Written to a temporary created 0600 (O_EXCL: never through someone else's file), then renamed.
  f.fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, S_IRUSR | S_IWUSR);
  if (f.fd < 0) failInput(kKeyName, tmp, std::string("cannot create: ") + std::strerror(errno));
  bool ok = ::fchmod(f.fd, S_IRUSR | S_IWUSR) == 0;
  std::size_t put = 0;
  while (ok && put < kSize) {
    const ssize_t n = ::write(f.fd, bytes_.data() + put, kSize - put);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) ok = false;
    else put += static_cast<std::size_t>(n);
  }
  ok = ok && ::fsync(f.fd) == 0;
  const int saved = errno;
  ::close(f.fd);
  f.fd = -1;
  if (!ok) {
    ::unlink(tmp.c_str());
    failInput(kKeyName, tmp, std::string("cannot write: ") + std::strerror(saved));
  }
  if (overwrite) {
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
      const int e = errno;
      ::unlink(tmp.c_str());
      failInput(kKeyName, path, std::string("cannot rename into place: ") + std::strerror(e));
    }
  } else if (::link(tmp.c_str(), path.c_str()) != 0) {  // link() fails if path exists
    const int e = errno;
    ::unlink(tmp.c_str());
    failInput(kKeyName, path,
              e == EEXIST ? std::string("exists already (pass --force to replace it)")
                          : std::string("cannot create: ") + std::strerror(e));
  } else {
    ::unlink(tmp.c_str());
  }
}

}  // namespace tractor_coop
