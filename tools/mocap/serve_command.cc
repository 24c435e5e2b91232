// `mocap serve --takes DIR --password-file FILE [--port N] [--bind ADDR] [--no-video]`: the box's
// web server for any folder of takes (a laptop with the card's copy; the tests), until SIGINT or
// SIGTERM. Closed takes with a review.avi and no review.mp4 get one in the background, as the box
// makes them (firmware/review_video.h), unless --no-video.
#include <csignal>
#include <iostream>
#include <memory>
#include <string>

#include "cli_support.h"
#include "command.h"
#include "mocap/firmware/review_video.h"

#if MOCAP_HAVE_WEB
#include "mocap/web/web_server.h"
#endif

namespace mocap::cli {

namespace {
struct ServeArgs {
  std::string takes, password_file, bind = "0.0.0.0";
  int port = 8080;
  bool no_video = false;
};

int run_serve(const ServeArgs& a) {
#if MOCAP_HAVE_WEB
  // Blocked before the server's threads start, so that they inherit the mask and sigwait here
  // is the only taker.
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);
  web::WebServerOptions options;
  options.takes_dir = a.takes;
  options.password_file = a.password_file;
  options.bind = a.bind;
  options.port = a.port;
  options.log = [](const std::string& line) { std::cerr << "mocap serve: " << line << "\n"; };
  auto server = web::WebServer::start(options);
  if (!server) return fail(server.error());
  std::cerr << "mocap serve: takes of " << a.takes << " on http://" << a.bind << ":"
            << (*server)->port() << "/" << std::endl;
  std::unique_ptr<firmware::ReviewVideoWorker> videos;
  if (!a.no_video) {
    firmware::ReviewVideoWorker::Options vo;
    vo.log = [](const std::string& line) { std::cout << "mocap serve: " << line << std::endl; };
    videos = std::make_unique<firmware::ReviewVideoWorker>(vo);
    videos->scan(a.takes);
    std::cout << "mocap serve: takes without review.mp4 get one in the background, made from "
                 "review.avi (--no-video: not)"
              << std::endl;
  }
  int signal = 0;
  sigwait(&stop, &signal);
  if (videos) videos->cancel();  // the one in progress is abandoned; the next serve makes it
  return 0;
#else
  (void)a;
  return fail("this mocap was built without the web server (libmicrohttpd-dev, libsodium-dev)");
#endif
}
}  // namespace

Command add_serve_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "serve", "Serve a folder of takes to browsers behind a password, as the box does");
  auto a = std::make_shared<ServeArgs>();
  cmd->add_option("--takes", a->takes, "the folder of takes")->required();
  cmd->add_option("--password-file", a->password_file, "the password's hash (mocap passwd FILE)")
      ->required();
  cmd->add_option("--port", a->port, "TCP port (0: any free one)")->capture_default_str();
  cmd->add_option("--bind", a->bind, "the address to listen on (127.0.0.1: this machine only)")
      ->capture_default_str();
  cmd->add_flag(
      "--no-video", a->no_video,
      "do not make review.mp4 (for phones' browsers) for takes that have only review.avi");
  return {cmd, [a] { return run_serve(*a); }};
}

}  // namespace mocap::cli
