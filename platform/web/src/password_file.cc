// The password file (see password_file.h).
#include "mocap/web/password_file.h"

#include <fcntl.h>
#include <sodium.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include <sys/stat.h>

namespace mocap::web {
namespace {

constexpr std::size_t kMaxPasswordBytes = 1024;
constexpr const char* kPrefix = "$argon2id$";

bool sodium_ready() { return sodium_init() >= 0; }

std::string errno_text(const std::string& path) { return path + ": " + std::strerror(errno); }

bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    done += static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace

Result<std::string> hash_password(const std::string& password) {
  if (password.empty()) return Error{"the password is empty"};
  if (password.size() > kMaxPasswordBytes)
    return Error{"the password is longer than " + std::to_string(kMaxPasswordBytes) + " bytes"};
  if (!sodium_ready()) return Error{"libsodium could not start"};
  char out[crypto_pwhash_STRBYTES];
  if (crypto_pwhash_str(out, password.data(), password.size(), crypto_pwhash_OPSLIMIT_INTERACTIVE,
                        crypto_pwhash_MEMLIMIT_INTERACTIVE) != 0)
    return Error{"hashing the password ran out of memory"};
  return std::string(out);
}

bool verify_password(const std::string& hash, const std::string& password) {
  if (!sodium_ready() || hash.rfind(kPrefix, 0) != 0 || hash.size() >= crypto_pwhash_STRBYTES ||
      password.size() > kMaxPasswordBytes)
    return false;
  char str[crypto_pwhash_STRBYTES] = {};
  std::memcpy(str, hash.data(), hash.size());
  return crypto_pwhash_str_verify(str, password.data(), password.size()) == 0;
}

Result<std::string> read_password_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return Error{"password file " + errno_text(path)};
  char buf[crypto_pwhash_STRBYTES + 2];
  std::size_t n = 0;
  while (n < sizeof buf) {
    const ssize_t r = ::read(fd, buf + n, sizeof buf - n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    n += static_cast<std::size_t>(r);
  }
  ::close(fd);
  std::string line(buf, n);
  if (const auto nl = line.find('\n'); nl != std::string::npos) line.resize(nl);
  if (line.empty()) return Error{"password file " + path + " is empty (set it with mocap passwd)"};
  if (line.rfind(kPrefix, 0) != 0 || line.size() >= crypto_pwhash_STRBYTES)
    return Error{"password file " + path +
                 " does not hold an Argon2id hash line (set it with mocap passwd)"};
  return line;
}

Status write_password_file(const std::string& path, const std::string& hash) {
  const std::string tmp = path + ".tmp";
  ::unlink(tmp.c_str());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0600);
  if (fd < 0) return Error{"password file " + errno_text(tmp)};
  // The mode is set explicitly: the umask may have cleared bits, never added them, but a
  // restrictive file is the point.
  const bool ok = ::fchmod(fd, 0600) == 0 && write_all(fd, hash + "\n") && ::fsync(fd) == 0;
  const int saved = errno;
  if (::close(fd) != 0 || !ok) {
    errno = ok ? errno : saved;
    const std::string error = "password file " + errno_text(tmp);
    ::unlink(tmp.c_str());
    return Error{error};
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string error = "password file " + errno_text(path);
    ::unlink(tmp.c_str());
    return Error{error};
  }
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  if (const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return Ok{};
}

}  // namespace mocap::web
