// The phone pages: the login page is open to all, the others (and their scripts) redirect there
// without a session. What the pages refer to: web_page_references_test.cc.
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
  EXPECT_EQ(get("/login.js").header("Content-Type"), "text/javascript; charset=utf-8");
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

TEST_F(WebServerTest, TheScriptsAndThreeJsAreServedWithASessionOnly) {
  const Session s = logged_in();
  for (const char* script :
       {"/app.js", "/take.js", "/skeleton_view.js", "/vendor/three/three.module.js",
        "/vendor/three/three.core.js", "/vendor/three/BVHLoader.js"}) {
    EXPECT_EQ(get(script).status, 303) << script;
    const HttpReply r = get(script, s.cookie);
    EXPECT_EQ(r.status, 200) << script;
    EXPECT_EQ(r.header("Content-Type"), "text/javascript; charset=utf-8") << script;
    // Whole, as in the folder (three.core.js: 1.5 MB).
    EXPECT_EQ(r.body, TakesFixture::read(default_assets_dir() + script)) << script;
  }
}

TEST_F(WebServerTest, OnlyTheListedPagesOfTheAssetsFolderAreServed) {
  const Session s = logged_in();
  for (const char* target : {"/index.html", "/login.html/", "/../login.html", "/web/app.js",
                             "/%6cogin.html", "/APP.JS", "/vendor/three/SOURCE.md",
                             "/vendor/three/", "/vendor/three/../../app.js", "/three.core.js"})
    EXPECT_EQ(get(target, s.cookie).status, 404) << target;
}

TEST_F(WebServerTest, AWrongPasswordInTheFormComesBackToTheLoginPage) {
  const HttpReply r = login("nope", {{"Accept", "text/html"}});
  EXPECT_EQ(r.status, 303);
  EXPECT_EQ(r.header("Location"), "/login.html#wrong");
  EXPECT_EQ(r.header("Set-Cookie"), "");
}

}  // namespace
}  // namespace mocap::web::test
