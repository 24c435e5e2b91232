// The pure parts of a request: byte ranges, form fields, same-origin checks.
#include <gtest/gtest.h>

#include "mocap/web/byte_range.h"
#include "mocap/web/form_body.h"
#include "mocap/web/request_guard.h"

namespace mocap::web {
namespace {

TEST(ByteRange, OneRangeInItsThreeForms) {
  auto r = parse_byte_range("bytes=10-19", 100);
  EXPECT_EQ(r.kind, ByteRange::part);
  EXPECT_EQ(r.first, 10u);
  EXPECT_EQ(r.length, 10u);
  r = parse_byte_range("bytes=90-", 100);
  EXPECT_EQ(r.first, 90u);
  EXPECT_EQ(r.length, 10u);
  r = parse_byte_range("bytes=-5", 100);
  EXPECT_EQ(r.first, 95u);
  EXPECT_EQ(r.length, 5u);
  r = parse_byte_range("bytes=50-1000", 100);  // clipped to the end
  EXPECT_EQ(r.length, 50u);
}

TEST(ByteRange, OthersAreWholeOrUnsatisfiable) {
  EXPECT_EQ(parse_byte_range("", 100).kind, ByteRange::whole);
  EXPECT_EQ(parse_byte_range("bytes=1-2,5-6", 100).kind, ByteRange::whole);
  EXPECT_EQ(parse_byte_range("bytes=5-1", 100).kind, ByteRange::whole);
  EXPECT_EQ(parse_byte_range("items=1-2", 100).kind, ByteRange::whole);
  EXPECT_EQ(parse_byte_range("bytes=x-", 100).kind, ByteRange::whole);
  EXPECT_EQ(parse_byte_range("bytes=100-", 100).kind, ByteRange::unsatisfiable);
  EXPECT_EQ(parse_byte_range("bytes=-0", 100).kind, ByteRange::unsatisfiable);
}

TEST(FormBody, FieldsAreDecoded) {
  EXPECT_EQ(form_field("password=a+b%21&x=1", "password"), "a b!");
  EXPECT_EQ(form_field("x=1&password=", "password"), "");
  EXPECT_FALSE(form_field("passwords=1", "password"));
  EXPECT_FALSE(form_field("password=%2", "password"));
  EXPECT_FALSE(form_field("password=%zz", "password"));
}

TEST(RequestGuard, OnlyThisServersOwnPagesOrNonBrowsersMayPost) {
  EXPECT_TRUE(same_origin("10.0.0.2:8080", "http://10.0.0.2:8080", ""));
  EXPECT_TRUE(same_origin("Box.local:8080", "http://box.LOCAL:8080", ""));
  EXPECT_TRUE(same_origin("10.0.0.2:8080", "", "http://10.0.0.2:8080/take/x"));
  EXPECT_TRUE(same_origin("10.0.0.2:8080", "", ""));  // curl: no browser, no other site
  EXPECT_FALSE(same_origin("10.0.0.2:8080", "http://10.0.0.2:8081", ""));
  EXPECT_FALSE(same_origin("10.0.0.2:8080", "http://evil.example", "http://10.0.0.2:8080/"));
  EXPECT_FALSE(same_origin("10.0.0.2:8080", "null", ""));
  EXPECT_FALSE(same_origin("", "http://10.0.0.2:8080", ""));
  EXPECT_FALSE(same_origin("10.0.0.2:8080", "", "http://10.0.0.2:8080.evil.example/"));
  EXPECT_FALSE(same_origin("10.0.0.2:8080", "http://user@10.0.0.2:8080", ""));
}

}  // namespace
}  // namespace mocap::web
