// The box's own routes on fake box callbacks: RECORD and MARK only with a session, from the
// box's own pages and with the session's CSRF token (else nothing is pressed), 404 under mocap
// serve; the box's state with free space and takes left.
#include <atomic>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "mocap/web/password_file.h"
#include "mocap/web/takes_space.h"
#include "mocap/web/web_routes.h"
#include "takes_fixture.h"

namespace mocap::web::test {
namespace {

constexpr const char* kBoxPassword = "box in the hall";
constexpr const char* kHost = "10.42.0.1";

const std::string& box_hash() {
  static const std::string h = hash_password(kBoxPassword).value();
  return h;
}

class BoxRoutes : public ::testing::Test {
 protected:
  // box: the callbacks a box sets; else as mocap serve.
  Routes& routes(bool box = true) {
    const std::string password_file = (takes_.root / "password").string();
    EXPECT_TRUE(write_password_file(password_file, box_hash()));
    RoutesOptions o;
    o.password_file = password_file;
    o.now_ms = [] { return std::int64_t{1'000'000}; };
    if (box) {
      o.box_state = [this] {
        ++state_calls_;
        return nlohmann::json{{"state", "ready"}, {"marks", 0}};
      };
      o.press = [this](BoxButton b) { pressed_.push_back(b); };
    }
    routes_.emplace(TakeCatalog::open(takes_.takes.string()).value(), std::move(o));
    return *routes_;
  }
  // A logged-in session: its cookie and CSRF token.
  std::pair<std::string, std::string> log_in() {
    Request r = same_site("POST", "/login");
    r.body = "password=box+in+the+hall";
    const Reply reply = routes_->handle(r);
    EXPECT_EQ(reply.status, 200) << reply.body;
    std::string cookie;
    for (const auto& [name, value] : reply.headers)
      if (name == "Set-Cookie")
        cookie = value.substr(value.find('=') + 1, value.find(';') - value.find('=') - 1);
    return {cookie, nlohmann::json::parse(reply.body)["csrf_token"].get<std::string>()};
  }
  static Request same_site(const std::string& method, const std::string& path) {
    Request r;
    r.method = method;
    r.path = path;
    r.client = "10.42.0.7";
    r.host = kHost;
    r.origin = std::string("http://") + kHost;
    return r;
  }
  Request press_request(const std::string& path, const std::string& cookie,
                        const std::string& csrf) {
    Request r = same_site("POST", path);
    r.cookie = cookie;
    r.csrf_header = csrf;
    return r;
  }

  TakesFixture takes_;
  std::optional<Routes> routes_;
  std::vector<BoxButton> pressed_;
  int state_calls_ = 0;
};

TEST_F(BoxRoutes, RecordAndMarkWithTheTokenArePressedOnce) {
  routes();
  const auto [cookie, csrf] = log_in();
  Reply r = routes_->handle(press_request("/api/record", cookie, csrf));
  EXPECT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(nlohmann::json::parse(r.body)["state"], "ready");
  // The token as a form field works too (a page's plain form).
  Request mark = press_request("/api/mark", cookie, "");
  mark.body = "csrf_token=" + csrf;
  r = routes_->handle(mark);
  EXPECT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(pressed_, (std::vector<BoxButton>{BoxButton::record, BoxButton::mark}));
}

TEST_F(BoxRoutes, ACrossSitePressIsRefusedAndNothingIsPressed) {
  routes();
  const auto [cookie, csrf] = log_in();
  Request r = press_request("/api/record", cookie, csrf);
  r.origin = "http://evil.example";
  EXPECT_EQ(routes_->handle(r).status, 403);
  r.origin = "";
  r.referer = "http://evil.example/page";
  EXPECT_EQ(routes_->handle(r).status, 403);
  r.origin = "null";
  EXPECT_EQ(routes_->handle(r).status, 403);
  EXPECT_TRUE(pressed_.empty());
}

TEST_F(BoxRoutes, AMissingOrWrongTokenIsRefusedAndNothingIsPressed) {
  routes();
  const auto [cookie, csrf] = log_in();
  EXPECT_EQ(routes_->handle(press_request("/api/mark", cookie, "")).status, 403);
  std::string wrong = csrf;
  wrong[0] = wrong[0] == 'a' ? 'b' : 'a';
  EXPECT_EQ(routes_->handle(press_request("/api/record", cookie, wrong)).status, 403);
  EXPECT_TRUE(pressed_.empty());
}

TEST_F(BoxRoutes, WithoutASessionItIs401AndNothingIsPressed) {
  routes();
  const auto [cookie, csrf] = log_in();
  const Reply r = routes_->handle(press_request("/api/record", "forged", csrf));
  EXPECT_EQ(r.status, 401);
  EXPECT_EQ(routes_->handle(press_request("/api/mark", "", csrf)).status, 401);
  EXPECT_TRUE(pressed_.empty());
  EXPECT_EQ(state_calls_, 0);
}

TEST_F(BoxRoutes, AGetDoesNotPress) {
  routes();
  const auto [cookie, csrf] = log_in();
  Request r = press_request("/api/record", cookie, csrf);
  r.method = "GET";
  EXPECT_EQ(routes_->handle(r).status, 405);
  EXPECT_TRUE(pressed_.empty());
}

TEST_F(BoxRoutes, UnderMocapServeThereIsNoBoxToPress) {
  routes(/*box=*/false);
  const auto [cookie, csrf] = log_in();
  const Reply r = routes_->handle(press_request("/api/record", cookie, csrf));
  EXPECT_EQ(r.status, 404);
  EXPECT_EQ(nlohmann::json::parse(r.body)["error"],
            "not a box: mocap serve serves a folder of takes");
  Request get = same_site("GET", "/api/state");
  get.cookie = cookie;
  const auto state = nlohmann::json::parse(routes_->handle(get).body);
  EXPECT_EQ(state["box"], false);
  EXPECT_EQ(state["state"], "folder");
  EXPECT_EQ(state["takes"], 3);
}

TEST_F(BoxRoutes, TheBoxsStateHasFreeSpaceAndTakesLeft) {
  routes();
  const auto [cookie, csrf] = log_in();
  Request get = same_site("GET", "/api/state");
  get.cookie = cookie;
  const Reply r = routes_->handle(get);
  ASSERT_EQ(r.status, 200);
  const auto j = nlohmann::json::parse(r.body);
  EXPECT_EQ(j["box"], true);
  EXPECT_EQ(j["state"], "ready");
  EXPECT_EQ(j["csrf_token"], csrf);
  const std::uint64_t free = j["free_bytes"].get<std::uint64_t>();
  EXPECT_GT(free, 0u);
  // Three closed takes of about 300 kB each: the free space over a take's size, give or take
  // what the file system did meanwhile.
  ASSERT_TRUE(j["takes_left"].is_number()) << r.body;
  const double per_take = 300000.0;
  EXPECT_NEAR(j["takes_left"].get<double>(), static_cast<double>(free) / per_take,
              static_cast<double>(free) / per_take * 0.01 + 1);
}

TEST(TakesSpace, TakesLeftAtTheRateOfTheRecentTakes) {
  // Newest first: 100 MB over 100 s and 50 MB over 50 s, 1 MB/s over a mean 75 s: 75 MB a take.
  const nlohmann::json takes = {{{"duration_s", 100.0}, {"size_bytes", 100'000'000}},
                                {{"duration_s", 50.0}, {"size_bytes", 50'000'000}},
                                {{"duration_s", 0.0}, {"size_bytes", 10}},  // not counted
                                {{"duration_s", 1000.0}, {"size_bytes", 1}}};
  const TakesSpace s = takes_space(750'000'000, takes, /*recent=*/2);
  EXPECT_EQ(s.free_bytes, 750'000'000u);
  EXPECT_EQ(s.takes_left, 10);
  EXPECT_EQ(s.seconds_left, 750);
  // The third take that counts (the one of 0 s does not) is the 1000 s take of 1 byte.
  EXPECT_GT(takes_space(750'000'000, takes, 3).seconds_left.value(), 750);
}

TEST(TakesSpace, NothingToGoByBeforeTheFirstTake) {
  const TakesSpace s = takes_space(1000, nlohmann::json::array());
  EXPECT_FALSE(s.takes_left);
  EXPECT_FALSE(s.seconds_left);
  EXPECT_FALSE(takes_space(1000, {{{"duration_s", 0.0}, {"size_bytes", 0}}}).takes_left);
}

TEST(TakesSpace, FreeBytesNamesAMissingFolder) {
  const auto f = free_bytes("/no/such/takes");
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().find("/no/such/takes"), std::string::npos);
  EXPECT_GT(free_bytes("/tmp").value(), 0u);
}

}  // namespace
}  // namespace mocap::web::test
