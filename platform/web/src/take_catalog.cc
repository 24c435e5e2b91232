// The takes folder as the web server sees it (see take_catalog.h).
#include "mocap/web/take_catalog.h"

#include <dirent.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <optional>
#include <utility>

#include <sys/stat.h>

namespace mocap::web {
namespace {

constexpr off_t kMaxTakeJsonBytes = 1 << 20;
const char* const kNotFound = "no such take file";

struct Fd {
  int fd = -1;
  explicit Fd(int f) : fd(f) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// A take folder directly under `dir_fd`, not through a symlink.
int open_take_dir(int dir_fd, const std::string& name) {
  if (!is_take_name(name)) return -1;
  return ::openat(dir_fd, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
}

// A regular file directly in `take_fd`, not through a symlink; -1 otherwise.
int open_regular(int take_fd, const char* file, struct stat& st) {
  const int fd = ::openat(take_fd, file, O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return -1;
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return -1;
  }
  return fd;
}

// take.json of a closed take, else nullopt.
std::optional<nlohmann::json> closed_take_json(int take_fd) {
  struct stat st {};
  const Fd f(open_regular(take_fd, "take.json", st));
  if (f.fd < 0 || st.st_size > kMaxTakeJsonBytes) return std::nullopt;
  std::string text(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t n = 0;
  while (n < text.size()) {
    const ssize_t r = ::read(f.fd, text.data() + n, text.size() - n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    n += static_cast<std::size_t>(r);
  }
  text.resize(n);
  auto doc = nlohmann::json::parse(text, nullptr, false);
  if (!doc.is_object()) return std::nullopt;
  const auto complete = doc.find("complete");
  if (complete == doc.end() || !complete->is_boolean() || !complete->get<bool>())
    return std::nullopt;
  return doc;
}

template <typename T>
T field(const nlohmann::json& doc, const char* key, T fallback) {
  const auto it = doc.find(key);
  if (it == doc.end()) return fallback;
  try {
    return it->get<T>();
  } catch (const nlohmann::json::exception&) {
    return fallback;
  }
}

nlohmann::json summary(const std::string& name, int take_fd, const nlohmann::json& doc) {
  nlohmann::json markers = nlohmann::json::array();
  if (const auto it = doc.find("markers"); it != doc.end() && it->is_array())
    for (const auto& m : *it)
      if (m.is_object())
        markers.push_back({{"frame", field(m, "frame", 0LL)}, {"t", field(m, "t", 0.0)}});
  bool calibrated = false;
  if (const auto it = doc.find("calibration"); it != doc.end() && it->is_object())
    calibrated = field(*it, "calibrated", false);
  std::uint64_t size = 0;
  nlohmann::json files = nlohmann::json::array();
  bool avi = false, mp4 = false;
  for (const auto* kind = take_file_kinds_begin(); kind != take_file_kinds_end(); ++kind) {
    struct stat st {};
    if (::fstatat(take_fd, kind->name, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode))
      continue;
    size += static_cast<std::uint64_t>(st.st_size);
    files.push_back(kind->name);
    avi |= std::strcmp(kind->name, "review.avi") == 0;
    mp4 |= std::strcmp(kind->name, "review.mp4") == 0;
  }
  // review.mp4 appears whole (renamed into place once written: firmware/review_video.h).
  const char* video = mp4 ? "ready" : avi ? "preparing" : "none";
  const auto rate = doc.find("frame_rate");
  return {{"name", name},
          {"start_time", field(doc, "start_time", std::string())},
          {"duration_s", field(doc, "duration_s", 0.0)},
          {"frames", field(doc, "frames", 0LL)},
          {"markers", markers},
          {"calibrated", calibrated},
          {"recovered", field(doc, "recovered", false)},
          {"size_bytes", size},
          {"files", files},
          {"video", video},
          {"frame_rate", rate != doc.end() && rate->is_number() ? *rate : nlohmann::json()}};
}

}  // namespace

TakeFile::TakeFile(TakeFile&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), size_(other.size_), kind_(other.kind_) {}

TakeFile& TakeFile::operator=(TakeFile&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    size_ = other.size_;
    kind_ = other.kind_;
  }
  return *this;
}

TakeFile::~TakeFile() {
  if (fd_ >= 0) ::close(fd_);
}

int TakeFile::release() { return std::exchange(fd_, -1); }

Result<TakeCatalog> TakeCatalog::open(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return Error{"takes folder " + dir + ": " + std::strerror(errno)};
  return TakeCatalog(dir, fd);
}

TakeCatalog::TakeCatalog(TakeCatalog&& other) noexcept
    : dir_(std::move(other.dir_)), fd_(std::exchange(other.fd_, -1)) {}

TakeCatalog::~TakeCatalog() {
  if (fd_ >= 0) ::close(fd_);
}

nlohmann::json TakeCatalog::list() const {
  std::vector<std::string> names;
  // A descriptor of its own: readdir moves the position, and several threads may list at once.
  const int list_fd = ::openat(fd_, ".", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (list_fd < 0) return nlohmann::json::array();
  DIR* d = ::fdopendir(list_fd);
  if (!d) {
    ::close(list_fd);
    return nlohmann::json::array();
  }
  while (const dirent* e = ::readdir(d))
    if (is_take_name(e->d_name)) names.emplace_back(e->d_name);
  ::closedir(d);
  std::sort(names.begin(), names.end(), newer_take_first);

  nlohmann::json takes = nlohmann::json::array();
  for (const auto& name : names) {
    const Fd take(open_take_dir(fd_, name));
    if (take.fd < 0) continue;
    if (auto doc = closed_take_json(take.fd)) takes.push_back(summary(name, take.fd, *doc));
  }
  return takes;
}

Result<TakeFile> TakeCatalog::open_file(const std::string& name, const std::string& file) const {
  const TakeFileKind* kind = take_file_kind(file);
  if (!kind) return Error{kNotFound};
  const Fd take(open_take_dir(fd_, name));
  if (take.fd < 0 || !closed_take_json(take.fd)) return Error{kNotFound};
  struct stat st {};
  const int fd = open_regular(take.fd, kind->name, st);
  if (fd < 0) return Error{kNotFound};
  return TakeFile(fd, static_cast<std::uint64_t>(st.st_size), kind);
}

}  // namespace mocap::web
