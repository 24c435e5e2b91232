// A folder of takes as the box leaves them, plus the traps an attacker would set: a secret file
// beside the takes folder, a symlink to it inside a take, a symlinked take folder, an open take
// (still recording), a file that is not a take's. Removed on destruction.
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <nlohmann/json.hpp>
#include <sys/stat.h>

namespace mocap::web::test {

inline constexpr const char* kSecret = "TOP-SECRET-NOT-A-TAKE";
// Closed takes, newest first as the server must list them.
inline constexpr const char* kNewest = "take-20261224-190000-2";
inline constexpr const char* kMiddle = "take-20261224-190000";
inline constexpr const char* kOldest = "take-20261224-180000";
inline constexpr const char* kOpenTake = "take-20261224-200000";       // complete: false
inline constexpr const char* kSymlinkedTake = "take-20261224-210000";  // -> a take outside

struct TakesFixture {
  std::filesystem::path root, takes, secret_file;

  TakesFixture() {
    char tmpl[] = "/tmp/mocap-web-test-XXXXXX";
    root = ::mkdtemp(tmpl);
    takes = root / "takes";
    std::filesystem::create_directories(takes);
    secret_file = root / "secret.txt";
    write(secret_file, std::string(kSecret) + "\n");

    make_take(takes / kOldest, true, false, 10.5, 2);
    make_take(takes / kMiddle, true, true, 3.0, 0);
    make_take(takes / kNewest, true, false, 1.0, 1);
    make_take(takes / kOpenTake, false, false, 0.0, 0);
    write(takes / kOldest / "notes.txt", kSecret);
    // A complete take outside the folder, reachable only through a symlink.
    make_take(root / "outside-take", true, false, 2.0, 0);
    write(root / "outside-take" / "take.bvh", kSecret);
    std::filesystem::create_directory_symlink(root / "outside-take", takes / kSymlinkedTake);
    // Inside a closed take, a served file name that points out.
    std::filesystem::remove(takes / kOldest / "markers.csv");
    std::filesystem::create_symlink(secret_file, takes / kOldest / "markers.csv");
    // Named like a take but a plain file.
    write(takes / "take-20261224-220000", kSecret);
  }
  ~TakesFixture() {
    std::error_code ec;
    std::filesystem::remove_all(root, ec);
  }
  TakesFixture(const TakesFixture&) = delete;
  TakesFixture& operator=(const TakesFixture&) = delete;

  std::string bvh_of(const char* take) const { return read(takes / take / "take.bvh"); }

  static void write(const std::filesystem::path& p, const std::string& text) {
    std::ofstream(p, std::ios::binary) << text;
  }
  static std::string read(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }

 private:
  static void make_take(const std::filesystem::path& dir, bool complete, bool recovered,
                        double duration_s, int markers) {
    std::filesystem::create_directories(dir);
    nlohmann::json m = nlohmann::json::array();
    std::string markers_csv = "frame,t\n";
    for (int i = 0; i < markers; ++i) {
      m.push_back({{"frame", 30 * (i + 1)}, {"t", 1.0 * (i + 1)}});
      markers_csv += std::to_string(30 * (i + 1)) + "," + std::to_string(i + 1) + "\n";
    }
    const nlohmann::json doc = {{"complete", complete},
                                {"recovered", recovered},
                                {"start_time", "2026-12-24T18:00:00.000Z"},
                                {"duration_s", duration_s},
                                {"frames", static_cast<int>(duration_s * 30)},
                                {"markers", m},
                                {"calibration", {{"calibrated", !recovered}}}};
    write(dir / "take.json", doc.dump(2) + "\n");
    write(dir / "markers.csv", markers_csv);
    write(dir / "joints2d.csv", "frame,t\n0,0\n");
    write(dir / "joints3d.csv", "frame,t\n0,0\n");
    // Binary-ish bytes, seeded by the folder's name, so that a download is checked byte by byte.
    std::mt19937 rng(static_cast<unsigned>(std::hash<std::string>{}(dir.filename().string())));
    std::string bvh = "HIERARCHY\n";
    for (int i = 0; i < 300000; ++i) bvh += static_cast<char>(rng() & 0xff);
    write(dir / "take.bvh", bvh);
  }
};

}  // namespace mocap::web::test
