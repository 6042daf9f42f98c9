#include "client/link/endpoint.h"

#include <gtest/gtest.h>

namespace sortie::link {
namespace {

TEST(Endpoint, HostAndPort) {
  auto e = ParseEndpoint("127.0.0.1:47801");
  ASSERT_TRUE(e) << e.error().message;
  EXPECT_EQ(e->host, "127.0.0.1");
  EXPECT_EQ(e->port, 47801);
  EXPECT_EQ(e->ToString(), "127.0.0.1:47801");
}

TEST(Endpoint, BareHostGetsTheDefaultPort) {
  auto e = ParseEndpoint("range.local");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->host, "range.local");
  EXPECT_EQ(e->port, kDefaultPort);
}

TEST(Endpoint, BracketedIpv6) {
  auto e = ParseEndpoint("[::1]:5000");
  ASSERT_TRUE(e) << e.error().message;
  EXPECT_EQ(e->host, "::1");
  EXPECT_EQ(e->port, 5000);
  EXPECT_EQ(e->ToString(), "[::1]:5000");
}

TEST(Endpoint, RejectsWhatIsNotHostPort) {
  for (const char* bad :
       {"", ":47800", "host:", "host:0", "host:65536", "host:12ab", "::1:80", "[::1", "[::1]x"}) {
    auto e = ParseEndpoint(bad);
    ASSERT_FALSE(e) << bad;
    EXPECT_NE(e.error().message.find(std::string("'") + bad + "'"), std::string::npos)
        << e.error().message;
  }
}

}  // namespace
}  // namespace sortie::link
