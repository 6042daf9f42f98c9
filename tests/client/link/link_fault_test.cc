// The link against fake servers that misbehave: garbage, oversized frames, replies of
// the wrong kind, silence, a closed port. Each outcome must be an error of the right
// kind, never a crash or a wait without end. The fake server shares the test's
// io_context, so the link's synchronous calls drive both.
#include <gtest/gtest.h>

#include <random>

#include "client/link/link.h"
#include "shared/wire/framing.h"

namespace sortie::link {
namespace {

using namespace std::chrono_literals;
namespace asio = boost::asio;
using asio::ip::tcp;

constexpr auto kWait = 20s;

// Accepts one connection on 127.0.0.1, reads the client's first frame (its Hello), then
// hands the socket and that message to `behaviour`, which writes whatever the test wants.
class FakeServer {
 public:
  using Behaviour = std::function<void(FakeServer&, const v1::ClientMessage& first)>;

  FakeServer(asio::io_context& io, Behaviour behaviour)
      : acceptor_(io, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0)),
        socket_(io),
        behaviour_(std::move(behaviour)) {
    acceptor_.async_accept(socket_, [this](const boost::system::error_code& ec) {
      if (!ec) ReadFirst();
    });
  }

  std::uint16_t Port() const { return acceptor_.local_endpoint().port(); }

  // Sends raw bytes (kept alive here until written).
  void Write(std::string bytes) {
    writes_.push_back(std::make_unique<std::string>(std::move(bytes)));
    asio::async_write(socket_, asio::buffer(*writes_.back()),
                      [](const boost::system::error_code&, std::size_t) {});
  }
  void Write(const v1::ServerMessage& message) { Write(wire::EncodeFrame(message)); }
  void Close() {
    boost::system::error_code ignored;
    socket_.shutdown(tcp::socket::shutdown_both, ignored);
    socket_.close(ignored);
  }

 private:
  void ReadFirst() {
    socket_.async_read_some(
        asio::buffer(buffer_), [this](const boost::system::error_code& ec, std::size_t n) {
          if (ec) return;
          reader_.Append(buffer_.data(), n);
          auto frame = reader_.Next();
          if (!frame || !*frame) return ReadFirst();
          v1::ClientMessage first;
          first.ParseFromArray((*frame)->data(), static_cast<int>((*frame)->size()));
          behaviour_(*this, first);
          Drain();
        });
  }
  void Drain() {
    socket_.async_read_some(asio::buffer(buffer_),
                            [this](const boost::system::error_code& ec, std::size_t) {
                              if (!ec) Drain();
                            });
  }

  tcp::acceptor acceptor_;
  tcp::socket socket_;
  Behaviour behaviour_;
  wire::FrameReader reader_;
  std::array<char, 4096> buffer_{};
  std::vector<std::unique_ptr<std::string>> writes_;
};

v1::ServerMessage WelcomeFor(const v1::ClientMessage& hello, std::uint32_t version = 1) {
  v1::ServerMessage m;
  m.set_request_id(hello.request_id());
  m.mutable_welcome()->set_protocol_version(version);
  m.mutable_welcome()->set_tick_rate_hz(1000);
  m.mutable_welcome()->set_heartbeat_timeout_ms(10000);
  return m;
}

class LinkFaultTest : public ::testing::Test {
 protected:
  // Connects a link to `server` and says Hello; returns the Hello's outcome.
  Result<HelloResult> HelloTo(FakeServer& server, Link& l) {
    auto c = l.Connect("127.0.0.1", server.Port());
    EXPECT_TRUE(c) << c.error().message;
    if (!c) return std::unexpected(c.error());
    return l.Hello({v1::ROLE_TRAINEE, "", "fault-test", ""});
  }

  asio::io_context io_;
};

TEST_F(LinkFaultTest, BytesThatDoNotParseAreMalformed) {
  FakeServer server(io_, [](FakeServer& s, const v1::ClientMessage&) {
    s.Write(std::string("\x03\xff\xff\xff", 4));
  });
  Link l(io_);
  auto hello = HelloTo(server, l);
  ASSERT_FALSE(hello);
  EXPECT_EQ(hello.error().kind, LinkErrorKind::kMalformed);
  EXPECT_NE(hello.error().message.find("does not parse"), std::string::npos)
      << hello.error().message;
  EXPECT_FALSE(l.IsOpen());
}

TEST_F(LinkFaultTest, OversizedFrameIsMalformed) {
  FakeServer server(io_, [](FakeServer& s, const v1::ClientMessage&) {
    s.Write(std::string("\x80\x80\x40", 3));  // announces 1 MiB
  });
  LinkOptions options;
  options.max_frame_bytes = 1024;
  Link l(io_, options);
  auto hello = HelloTo(server, l);
  ASSERT_FALSE(hello);
  EXPECT_EQ(hello.error().kind, LinkErrorKind::kMalformed);
  EXPECT_NE(hello.error().message.find("larger than the maximum"), std::string::npos)
      << hello.error().message;
}

TEST_F(LinkFaultTest, InvalidLengthPrefixIsMalformed) {
  FakeServer server(
      io_, [](FakeServer& s, const v1::ClientMessage&) { s.Write(std::string(6, '\x80')); });
  LinkOptions options;
  options.max_frame_bytes = std::size_t{1} << 40;  // so only the prefix's length can fail
  Link l(io_, options);
  auto hello = HelloTo(server, l);
  ASSERT_FALSE(hello);
  EXPECT_EQ(hello.error().kind, LinkErrorKind::kMalformed);
}

TEST_F(LinkFaultTest, ReplyOfTheWrongKindIsMalformed) {
  FakeServer server(io_, [](FakeServer& s, const v1::ClientMessage& hello) {
    v1::ServerMessage m;
    m.set_request_id(hello.request_id());
    m.mutable_pong();
    s.Write(m);
  });
  Link l(io_);
  auto hello = HelloTo(server, l);
  ASSERT_FALSE(hello);
  EXPECT_EQ(hello.error().kind, LinkErrorKind::kMalformed);
  EXPECT_NE(hello.error().message.find("expected Welcome"), std::string::npos)
      << hello.error().message;
}

TEST_F(LinkFaultTest, MessageWithoutABodyIsMalformed) {
  FakeServer server(io_, [](FakeServer& s, const v1::ClientMessage& hello) {
    v1::ServerMessage m;
    m.set_request_id(hello.request_id());
    s.Write(m);
  });
  Link l(io_);
  auto hello = HelloTo(server, l);
  ASSERT_FALSE(hello);
  EXPECT_EQ(hello.error().kind, LinkErrorKind::kMalformed);
}

TEST_F(LinkFaultTest, WelcomeOfAnotherProtocolVersionIsRefusedHere) {
  FakeServer server(
      io_, [](FakeServer& s, const v1::ClientMessage& hello) { s.Write(WelcomeFor(hello, 2)); });
  Link l(io_);
  auto hello = HelloTo(server, l);
  ASSERT_FALSE(hello);
  EXPECT_EQ(hello.error().kind, LinkErrorKind::kMalformed);
  EXPECT_NE(hello.error().message.find("protocol version 2"), std::string::npos);
  EXPECT_FALSE(l.IsOpen());
}

TEST_F(LinkFaultTest, SilentServerTimesOutAndTheLinkStaysUsable) {
  FakeServer server(io_, [](FakeServer&, const v1::ClientMessage&) {});
  LinkOptions options;
  options.request_timeout = 200ms;
  Link l(io_, options);
  auto hello = HelloTo(server, l);
  ASSERT_FALSE(hello);
  EXPECT_EQ(hello.error().kind, LinkErrorKind::kTimeout);
  EXPECT_TRUE(l.IsOpen()) << "a request timing out does not end the connection";
}

TEST_F(LinkFaultTest, ServerClosingDuringARequestIsDisconnected) {
  FakeServer server(io_, [](FakeServer& s, const v1::ClientMessage&) { s.Close(); });
  Link l(io_);
  std::optional<LinkError> reported;
  l.SetErrorHandler([&](const LinkError& e) { reported = e; });
  auto hello = HelloTo(server, l);
  ASSERT_FALSE(hello);
  EXPECT_EQ(hello.error().kind, LinkErrorKind::kDisconnected);
  ASSERT_TRUE(reported);
  EXPECT_EQ(reported->kind, LinkErrorKind::kDisconnected);
  EXPECT_TRUE(reported->fatal);
}

TEST_F(LinkFaultTest, ClosedPortIsConnectFailed) {
  std::uint16_t port = 0;
  {
    tcp::acceptor probe(io_, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
    port = probe.local_endpoint().port();
  }  // closed again: nothing listens there now
  Link l(io_);
  auto c = l.Connect("127.0.0.1", port);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().kind, LinkErrorKind::kConnectFailed);
  EXPECT_NE(c.error().message.find("127.0.0.1:" + std::to_string(port)), std::string::npos)
      << c.error().message;
  // One link is one connection.
  auto again = l.Connect("127.0.0.1", port);
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().kind, LinkErrorKind::kNotConnected);
}

TEST_F(LinkFaultTest, UnsolicitedErrorReachesTheHandlerAndGarbageThenEndsTheLink) {
  FakeServer* fake = nullptr;
  FakeServer server(io_, [&fake](FakeServer& s, const v1::ClientMessage& hello) {
    fake = &s;
    s.Write(WelcomeFor(hello));
    v1::ServerMessage error;
    error.mutable_error()->set_code(v1::ERROR_CODE_INVALID_INPUT);
    error.mutable_error()->set_message("stick.roll is NaN");
    s.Write(error);
  });
  Link l(io_);
  std::vector<LinkError> reported;
  l.SetErrorHandler([&](const LinkError& e) { reported.push_back(e); });
  ASSERT_TRUE(HelloTo(server, l));
  ASSERT_TRUE(l.RunUntil([&] { return !reported.empty(); }, kWait));
  EXPECT_EQ(reported[0].kind, LinkErrorKind::kRefused);
  EXPECT_EQ(reported[0].code, v1::ERROR_CODE_INVALID_INPUT);
  EXPECT_FALSE(reported[0].fatal);
  EXPECT_TRUE(l.IsOpen());

  // A request in flight when garbage arrives fails with the same error the handler gets.
  std::optional<Result<v1::SessionList>> list;
  l.AsyncListSessions([&](Result<v1::SessionList> r) { list = std::move(r); });
  ASSERT_NE(fake, nullptr);
  fake->Write(std::string("\x02\xff\xff", 3));
  ASSERT_TRUE(l.RunUntil([&] { return list.has_value() && reported.size() == 2; }, kWait));
  ASSERT_FALSE(*list);
  EXPECT_EQ(list->error().kind, LinkErrorKind::kMalformed);
  EXPECT_EQ(reported[1].kind, LinkErrorKind::kMalformed);
  EXPECT_TRUE(reported[1].fatal);
  EXPECT_FALSE(l.IsOpen());
}

TEST_F(LinkFaultTest, RandomBytesNeverCrash) {
  // Fixed seed: the same fifty streams every run.
  std::mt19937 random(20240601);
  for (int round = 0; round < 50; ++round) {
    std::uniform_int_distribution<int> length(1, 300), byte(0, 255);
    std::string garbage(static_cast<std::size_t>(length(random)), '\0');
    for (char& c : garbage) c = static_cast<char>(byte(random));
    FakeServer server(io_, [&garbage](FakeServer& s, const v1::ClientMessage& hello) {
      // Sometimes a valid Welcome first, so the garbage also hits a welcomed link.
      if (garbage[0] & 1) s.Write(WelcomeFor(hello));
      s.Write(garbage);
      s.Close();
    });
    LinkOptions options;
    options.request_timeout = 2s;
    Link l(io_, options);
    auto hello = HelloTo(server, l);
    if (hello) {
      // Welcomed; whatever follows ends the link (the server closes) or times out.
      auto list = l.ListSessions();
      EXPECT_FALSE(list) << "round " << round;
    } else {
      EXPECT_FALSE(hello.error().message.empty()) << "round " << round;
    }
  }
}

TEST_F(LinkFaultTest, DestroyedLinkCallsNothingBack) {
  FakeServer server(io_, [](FakeServer&, const v1::ClientMessage&) {});
  bool called = false;
  {
    Link l(io_);
    ASSERT_TRUE(l.Connect("127.0.0.1", server.Port()));
    l.AsyncHello({v1::ROLE_TRAINEE, "", "gone", ""}, [&](Result<HelloResult>) { called = true; });
  }
  // Let everything the link left behind run out.
  io_.restart();
  io_.run_for(300ms);
  EXPECT_FALSE(called);
}

TEST_F(LinkFaultTest, CloseFailsPendingRequestsOnce) {
  FakeServer server(io_, [](FakeServer&, const v1::ClientMessage&) {});
  Link l(io_);
  ASSERT_TRUE(l.Connect("127.0.0.1", server.Port()));
  int calls = 0;
  std::optional<LinkError> error;
  l.AsyncHello({v1::ROLE_TRAINEE, "", "closing", ""}, [&](Result<HelloResult> r) {
    ++calls;
    if (!r) error = r.error();
  });
  l.Close();
  EXPECT_EQ(calls, 0) << "never from inside the call";
  ASSERT_TRUE(l.RunUntil([&] { return calls > 0; }, kWait));
  io_.restart();
  io_.run_for(100ms);
  EXPECT_EQ(calls, 1);
  ASSERT_TRUE(error);
  EXPECT_EQ(error->kind, LinkErrorKind::kDisconnected);
}

}  // namespace
}  // namespace sortie::link
