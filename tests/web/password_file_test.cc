// The password file: a salted Argon2id hash, verified only by the right password, written 0600.
#include "mocap/web/password_file.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <sys/stat.h>

namespace mocap::web {
namespace {

struct TempDir {
  std::filesystem::path path;
  TempDir() {
    char tmpl[] = "/tmp/mocap-pw-test-XXXXXX";
    path = ::mkdtemp(tmpl);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
};

TEST(PasswordFile, OnlyTheRightPasswordVerifies) {
  const auto hash = hash_password("pas de deux");
  ASSERT_TRUE(hash) << hash.error();
  EXPECT_EQ(hash->rfind("$argon2id$", 0), 0u) << *hash;
  EXPECT_EQ(hash->find("pas de deux"), std::string::npos);
  EXPECT_TRUE(verify_password(*hash, "pas de deux"));
  EXPECT_FALSE(verify_password(*hash, "pas de deux "));
  EXPECT_FALSE(verify_password(*hash, ""));
  EXPECT_FALSE(verify_password("pas de deux", "pas de deux"));  // a clear-text "hash"
}

TEST(PasswordFile, TheSameWordHashesDifferentlyEachTime) {
  EXPECT_NE(hash_password("plie").value(), hash_password("plie").value());
}

TEST(PasswordFile, AnEmptyPasswordIsRefused) { EXPECT_FALSE(hash_password("")); }

TEST(PasswordFile, WrittenOwnerOnlyAndReadBack) {
  const TempDir dir;
  const std::string path = (dir.path / "password").string();
  const std::string hash = hash_password("jete").value();
  ASSERT_TRUE(write_password_file(path, hash));
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_EQ(read_password_file(path).value(), hash);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  // Replacing it keeps the mode even when the old file was world-readable.
  std::filesystem::permissions(path, std::filesystem::perms::all);
  ASSERT_TRUE(write_password_file(path, hash_password("saut").value()));
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  EXPECT_TRUE(verify_password(read_password_file(path).value(), "saut"));
}

TEST(PasswordFile, ReadingNamesTheFileAndTheFault) {
  const TempDir dir;
  const std::string missing = (dir.path / "missing").string();
  EXPECT_NE(read_password_file(missing).error().find(missing), std::string::npos);
  const std::string empty = (dir.path / "empty").string();
  std::ofstream(empty).flush();
  EXPECT_NE(read_password_file(empty).error().find("is empty"), std::string::npos);
  const std::string clear = (dir.path / "clear").string();
  std::ofstream(clear) << "secret\n";
  EXPECT_NE(read_password_file(clear).error().find("Argon2id"), std::string::npos);
}

TEST(PasswordFile, WritingIntoAMissingFolderNamesIt) {
  const TempDir dir;
  const std::string path = (dir.path / "no" / "password").string();
  const Status s = write_password_file(path, hash_password("x").value());
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find(path), std::string::npos) << s.error();
}

}  // namespace
}  // namespace mocap::web
