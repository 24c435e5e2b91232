// The web server inside the box (platform/web; docs/BOX.md, Takes from a phone): the closed takes
// and the box's state (BoxControl) for phones behind a password, RECORD and MARK from the page.
// Its threads see the frame loop only through the BoxControl. A build without platform/web logs
// that the server is not built, and the box records as ever.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "mocap/firmware/box_control.h"
#include "mocap/firmware/config.h"

namespace mocap::firmware {

// One line of the box's log, without its newline.
using LogLine = std::function<void(const std::string& line)>;

// The first boot without a screen: when web.first_boot_password_file exists, its first line (a
// BOM and a CR dropped) is hashed into web.password_file (mode 0600, replaced atomically; owned
// by the owner of its folder when run as root), then the clear file is overwritten and removed.
// It also replaces an existing password: whoever holds the card has the takes anyway. Logs what it
// did, or why not. Returns whether the password file exists afterwards.
bool settle_first_boot_password(const WebConfig& web, const LogLine& log);

class BoxWeb {
 public:
  // When config.web.enabled: the first-boot password, then the server on web.bind and web.port
  // over config.output_dir (created if missing). Never stops the box: why it does not run (off,
  // no password, the port in use or privileged, an address not the box's) is logged once
  // ("web: not started: ...") and nullptr returned. Once it listens it logs
  // "web: http://ADDR:PORT/ ..." (web.port 0: the port chosen). `log` is also called from the
  // server's threads (refused logins), one call at a time.
  static std::unique_ptr<BoxWeb> start(const BoxConfig& config, BoxControl& control,
                                       const LogLine& log);
  ~BoxWeb();
  BoxWeb(const BoxWeb&) = delete;
  BoxWeb& operator=(const BoxWeb&) = delete;
  int port() const;

  struct Server;

 private:
  explicit BoxWeb(std::unique_ptr<Server> server);
  std::unique_ptr<Server> server_;
};

}  // namespace mocap::firmware
