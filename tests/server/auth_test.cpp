// Tests for server/auth.cpp.
#include "auth.h"

#include <gtest/gtest.h>

#include <set>

#include "test_support.h"

namespace mudcrack::server {
namespace {

class AuthTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(MetadataStore::Open(dir_ / "store.db", &store_).ok());
    token_ = NewToken();
    ASSERT_TRUE(store_->AddUser("alice", HashToken(token_), false, nullptr).ok());
  }
  testing::TempDir dir_;
  std::unique_ptr<MetadataStore> store_;
  std::string token_;
};

TEST_F(AuthTest, TokensAreLongRandomAndUrlSafe) {
  std::set<std::string> seen;
  for (int k = 0; k < 100; ++k) {
    std::string t = NewToken();
    EXPECT_EQ(t.size(), 4u + 43u);
    EXPECT_EQ(t.rfind("mct_", 0), 0u);
    EXPECT_EQ(t.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_", 4), std::string::npos);
    seen.insert(t);
  }
  EXPECT_EQ(seen.size(), 100u);
}

TEST_F(AuthTest, HashIsSha256Hex) {
  // SHA-256("abc")
  EXPECT_EQ(HashToken("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST_F(AuthTest, AValidBearerTokenIdentifiesItsUser) {
  Authenticator auth(store_.get());
  User u;
  ASSERT_TRUE(auth.Authenticate("Bearer " + token_, &u).ok());
  EXPECT_EQ(u.name, "alice");
  EXPECT_FALSE(u.admin);
  EXPECT_TRUE(auth.Authenticate("bearer  " + token_ + " ", &u).ok());
}

TEST_F(AuthTest, MissingMalformedOrUnknownTokensAreUnauthenticated) {
  Authenticator auth(store_.get());
  User u;
  for (const std::string& h : {std::string(), std::string("Bearer"), std::string("Basic abc"), std::string("Bearer wrong"),
                               "Bearer " + token_ + "x", "Bearer " + std::string(1000, 'a')})
    EXPECT_EQ(auth.Authenticate(h, &u).code, ErrorCode::kUnauthenticated) << h;
}

TEST_F(AuthTest, OnlyTheTokensHashIsStored) {
  std::string db = testing::ReadFile(dir_ / "store.db") + testing::ReadFile(dir_ / "store.db-wal");
  EXPECT_EQ(db.find(token_), std::string::npos);
  EXPECT_NE(db.find(HashToken(token_)), std::string::npos);
}

TEST_F(AuthTest, UserNamesAreChecked) {
  EXPECT_TRUE(ValidateUserName("alice.b-2_x").ok());
  EXPECT_EQ(ValidateUserName("").code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(ValidateUserName("-x").code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(ValidateUserName("a b").code, ErrorCode::kInvalidArgument);
  EXPECT_EQ(ValidateUserName(std::string(65, 'a')).code, ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace mudcrack::server
