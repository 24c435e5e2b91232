// The phone pages: the login page is open to all, the others redirect there without a session,
// and nothing in them is fetched from another server.
#include <filesystem>

#include <gtest/gtest.h>

#include "server_fixture.h"

namespace mocap::web::test {
namespace {

TEST_F(WebServerTest, WithoutASessionThePagesRedirectToTheLoginPage) {
  for (const char* page : {"/", "/take.html"}) {
    const HttpReply r = get(page);
    EXPECT_EQ(r.status, 303) << page;
    EXPECT_EQ(r.header("Location"), "/login.html") << page;
    EXPECT_FALSE(reveals(r)) << page;
  }
}

TEST_F(WebServerTest, TheLoginPageAndItsFilesNeedNoSession) {
  EXPECT_EQ(get("/login.html").header("Content-Type"), "text/html; charset=utf-8");
  EXPECT_EQ(get("/app.js").header("Content-Type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(get("/style.css").header("Content-Type"), "text/css; charset=utf-8");
  const HttpReply login = get("/login.html");
  EXPECT_EQ(login.status, 200);
  EXPECT_NE(login.body.find("name=\"password\""), std::string::npos);
}

TEST_F(WebServerTest, WithASessionThePagesAreServed) {
  const Session s = logged_in();
  const HttpReply r = get("/", s.cookie);
  EXPECT_EQ(r.status, 200);
  EXPECT_NE(r.body.find("data-page=\"takes\""), std::string::npos);
  EXPECT_EQ(get("/take.html", s.cookie).status, 200);
}

TEST_F(WebServerTest, OnlyTheListedPagesOfTheAssetsFolderAreServed) {
  const Session s = logged_in();
  for (const char* target :
       {"/index.html", "/login.html/", "/../login.html", "/web/app.js", "/%6cogin.html", "/APP.JS"})
    EXPECT_EQ(get(target, s.cookie).status, 404) << target;
}

TEST_F(WebServerTest, AWrongPasswordInTheFormComesBackToTheLoginPage) {
  const HttpReply r = login("nope", {{"Accept", "text/html"}});
  EXPECT_EQ(r.status, 303);
  EXPECT_EQ(r.header("Location"), "/login.html#wrong");
  EXPECT_EQ(r.header("Set-Cookie"), "");
}

TEST(WebPages, NothingIsFetchedFromAnotherServer) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(default_assets_dir())) {
    const std::string text = TakesFixture::read(entry.path());
    for (const char* remote : {"http:", "https:", "//cdn", "src=\"//", "href=\"//"})
      EXPECT_EQ(text.find(remote), std::string::npos) << entry.path() << ": " << remote;
    ++files;
  }
  EXPECT_GE(files, 5);
}

}  // namespace
}  // namespace mocap::web::test
