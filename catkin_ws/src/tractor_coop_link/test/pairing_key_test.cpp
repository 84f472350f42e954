#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <string>

#include "TestUtil.hpp"
#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_link/PairingKey.hpp"

using tractor_coop::InvalidInput;
using tractor_coop::PairingKey;
using tractor_coop::test::TempDir;
using tractor_coop::test::writeBytes;

namespace {

// The error message of loading `path`, or "" if it loaded.
std::string loadError(const std::string& path) {
  try {
    PairingKey::fromFile(path);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

mode_t modeOf(const std::string& path) {
  struct stat st {};
  EXPECT_EQ(::stat(path.c_str(), &st), 0);
  return st.st_mode & 07777;
}

std::vector<std::uint8_t> countingBytes(std::size_t n) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(i * 7 + 1);
  return v;
}

}  // namespace

TEST(PairingKey, Reads32RawBytesFromA0600File) {
  TempDir dir;
  const auto bytes = countingBytes(32);
  writeBytes(dir.file("k"), bytes, 0600);
  const PairingKey key = PairingKey::fromFile(dir.file("k"));
  EXPECT_TRUE(std::equal(bytes.begin(), bytes.end(), key.bytes().begin()));
  writeBytes(dir.file("ro"), bytes, 0400);
  EXPECT_EQ(PairingKey::fromFile(dir.file("ro")).bytes(), key.bytes());
}

TEST(PairingKey, MissingFileIsAnErrorNamingIt) {
  TempDir dir;
  const std::string err = loadError(dir.file("absent.key"));
  EXPECT_NE(err.find(dir.file("absent.key")), std::string::npos) << err;
  EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
}

TEST(PairingKey, WrongSizeIsAnErrorNamingFileAndSize) {
  TempDir dir;
  for (std::size_t n : {0u, 31u, 33u, 64u}) {
    const std::string path = dir.file("k" + std::to_string(n));
    writeBytes(path, countingBytes(n), 0600);
    const std::string err = loadError(path);
    EXPECT_NE(err.find(path), std::string::npos) << err;
    EXPECT_NE(err.find("holds " + std::to_string(n) + " bytes"), std::string::npos) << err;
  }
}

TEST(PairingKey, FileOthersCanReadIsAnErrorNamingFileAndMode) {
  TempDir dir;
  for (mode_t mode : {0644, 0640, 0604, 0660, 0602}) {
    const std::string path = dir.file("k");
    writeBytes(path, countingBytes(32), mode);
    const std::string err = loadError(path);
    char octal[8];
    std::snprintf(octal, sizeof(octal), "%04o", static_cast<unsigned>(mode));
    EXPECT_NE(err.find(path), std::string::npos) << err;
    EXPECT_NE(err.find(std::string("mode ") + octal), std::string::npos) << err;
  }
}

TEST(PairingKey, DirectoryIsNotAKey) {
  TempDir dir;
  ::mkdir(dir.file("d").c_str(), 0700);
  EXPECT_NE(loadError(dir.file("d")).find("not a regular file"), std::string::npos);
}

TEST(PairingKey, WriteFileCreates0600AndRefusesToOverwrite) {
  TempDir dir;
  const std::string path = dir.file("pair.key");
  const PairingKey a = PairingKey::generate();
  a.writeFile(path, false);
  EXPECT_EQ(modeOf(path), 0600u);
  EXPECT_EQ(PairingKey::fromFile(path).bytes(), a.bytes());

  const PairingKey b = PairingKey::generate();
  EXPECT_NE(a.bytes(), b.bytes());  // 2^-256 chance of a false failure
  EXPECT_THROW(b.writeFile(path, false), InvalidInput);
  EXPECT_EQ(PairingKey::fromFile(path).bytes(), a.bytes());
  b.writeFile(path, true);
  EXPECT_EQ(PairingKey::fromFile(path).bytes(), b.bytes());
  EXPECT_EQ(modeOf(path), 0600u);
}

TEST(PairingKey, KeygenToolWritesALoadableKeyAndKeepsExistingOnes) {
  TempDir dir;
  const std::string path = dir.file("tool.key");
  const std::string tool = TRACTOR_COOP_KEYGEN;
  ASSERT_EQ(std::system((tool + " '" + path + "' > /dev/null").c_str()), 0);
  EXPECT_EQ(modeOf(path), 0600u);
  const PairingKey first = PairingKey::fromFile(path);
  EXPECT_NE(std::system((tool + " '" + path + "' 2> /dev/null").c_str()), 0);
  EXPECT_EQ(PairingKey::fromFile(path).bytes(), first.bytes());
  ASSERT_EQ(std::system((tool + " --force '" + path + "' > /dev/null").c_str()), 0);
  EXPECT_NE(PairingKey::fromFile(path).bytes(), first.bytes());
}
