// The server refuses to start with errors that name what is wrong.
#include <gtest/gtest.h>

#include "server_fixture.h"

namespace mocap::web::test {
namespace {

WebServerOptions options_for(const TakesFixture& takes, const std::string& password_file) {
  WebServerOptions o;
  o.takes_dir = takes.takes.string();
  o.password_file = password_file;
  o.bind = "127.0.0.1";
  o.port = 0;
  return o;
}

TEST_F(WebServerTest, AMissingTakesFolderIsNamed) {
  WebServerOptions o = options_for(takes_, password_file_);
  o.takes_dir = (takes_.root / "no-such").string();
  const auto s = WebServer::start(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("takes folder " + o.takes_dir), std::string::npos) << s.error();
}

TEST_F(WebServerTest, AnUnreadableOrBadPasswordFileIsNamed) {
  WebServerOptions o = options_for(takes_, (takes_.root / "none").string());
  auto s = WebServer::start(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("password file " + o.password_file), std::string::npos) << s.error();
  TakesFixture::write(takes_.root / "plain", "rehearsal\n");
  o.password_file = (takes_.root / "plain").string();
  s = WebServer::start(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("not hold an Argon2id hash"), std::string::npos) << s.error();
}

TEST_F(WebServerTest, APortInUseIsNamed) {
  WebServerOptions o = options_for(takes_, password_file_);
  o.port = port();
  const auto s = WebServer::start(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("port " + std::to_string(port()) + " on 127.0.0.1 is in use"),
            std::string::npos)
      << s.error();
}

TEST_F(WebServerTest, AnAddressNotOfThisMachineIsNamed) {
  WebServerOptions o = options_for(takes_, password_file_);
  o.bind = "192.0.2.1";  // TEST-NET-1: never a local address
  auto s = WebServer::start(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("192.0.2.1 is not an address of this machine"), std::string::npos)
      << s.error();
  o.bind = "box.local";
  s = WebServer::start(o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().find("'box.local' is not an IPv4 or IPv6 address"), std::string::npos);
}

}  // namespace
}  // namespace mocap::web::test
