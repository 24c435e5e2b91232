// `mocap passwd FILE`: a new password, one line on standard input, stored in FILE as its salted
// Argon2id hash (web/password_file.h; the box's password file is the same format).
#include <termios.h>
#include <unistd.h>

#include <iostream>
#include <memory>
#include <string>

#include "cli_support.h"
#include "command.h"

#if MOCAP_HAVE_WEB
#include "mocap/web/password_file.h"
#endif

namespace mocap::cli {

namespace {
// One line from standard input; typed at a terminal it is not echoed.
bool read_password_line(std::string& line) {
  termios saved{};
  const bool tty = ::isatty(STDIN_FILENO) && ::tcgetattr(STDIN_FILENO, &saved) == 0;
  if (tty) {
    std::cerr << "new password: " << std::flush;
    termios quiet = saved;
    quiet.c_lflag &= ~static_cast<tcflag_t>(ECHO);
    ::tcsetattr(STDIN_FILENO, TCSAFLUSH, &quiet);
  }
  const bool got = static_cast<bool>(std::getline(std::cin, line));
  if (tty) {
    ::tcsetattr(STDIN_FILENO, TCSAFLUSH, &saved);
    std::cerr << "\n";
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return got;
}

int run_passwd(const std::string& file) {
#if MOCAP_HAVE_WEB
  std::string password;
  if (!read_password_line(password)) return fail("no password on standard input (one line)");
  auto hash = web::hash_password(password);
  if (!hash) return fail(hash.error());
  if (auto s = web::write_password_file(file, *hash); !s) return fail(s.error());
  std::cerr << "mocap passwd: " << file << " holds the new password's hash\n";
  return 0;
#else
  (void)file;
  (void)read_password_line;
  return fail("this mocap was built without the web server (libmicrohttpd-dev, libsodium-dev)");
#endif
}
}  // namespace

Command add_passwd_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "passwd",
      "Set the web server's password: one line on standard input, stored as a salted "
      "hash in FILE (mode 0600)");
  auto file = std::make_shared<std::string>();
  cmd->add_option("file", *file, "the password file")->required();
  return {cmd, [file] { return run_passwd(*file); }};
}

}  // namespace mocap::cli
