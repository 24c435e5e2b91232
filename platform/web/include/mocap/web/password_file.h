// The web server's password file: one line, the password's salted Argon2id hash in libsodium's
// crypto_pwhash_str form (the PHC string `$argon2id$v=19$m=65536,t=2,p=1$<salt>$<hash>`, salt and
// hash base64), then a newline. The password itself is never stored. `mocap passwd` writes it;
// the box and `mocap serve` read it.
#pragma once

#include <string>

#include "mocap/core/result.h"

namespace mocap::web {

// The hash line for `password` (a fresh random salt each call; libsodium's interactive limits:
// 64 MiB and ~0.1-0.5 s of one core). Errors: empty password, out of memory.
Result<std::string> hash_password(const std::string& password);
// Whether `password` matches `hash` (constant time in the password; false for a malformed hash).
// Costs what hashing costs: callers limit how often it runs (LoginLimiter).
bool verify_password(const std::string& hash, const std::string& password);
// The hash in `path`. Errors name the file: unreadable, empty, not an Argon2id hash line.
Result<std::string> read_password_file(const std::string& path);
// Writes `hash` to `path` through a temporary file in the same folder (mode 0600, fsync,
// rename), so a power cut leaves the old password or the new one. Errors name the file.
Status write_password_file(const std::string& path, const std::string& hash);

}  // namespace mocap::web
