// A TCP proxy on 127.0.0.1 that delays every byte by a fixed time in each direction:
// a real network's latency between a test's client and a real server, on loopback.
// Its own io_context on its own thread; stops (closing every connection) when
// destroyed. Header-only: for tests.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <boost/asio.hpp>

namespace sortie::testing {

class DelayProxy {
 public:
  // Listens on an ephemeral port of 127.0.0.1 and forwards each connection to
  // upstream_host:upstream_port, `delay` later in both directions.
  DelayProxy(std::string upstream_host, std::uint16_t upstream_port, std::chrono::microseconds delay)
      : upstream_host_(std::move(upstream_host)), upstream_port_(upstream_port), delay_(delay) {
    using boost::asio::ip::tcp;
    acceptor_.open(tcp::v4());
    acceptor_.set_option(tcp::acceptor::reuse_address(true));
    acceptor_.bind(tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
    acceptor_.listen();
    port_ = acceptor_.local_endpoint().port();
    Accept();
    thread_ = std::thread([this] { io_.run(); });
  }
  ~DelayProxy() {
    boost::asio::post(io_, [this] {
      boost::system::error_code ignored;
      acceptor_.close(ignored);
      for (auto& p : pipes_) p->Close();
    });
    work_.reset();
    io_.stop();
    thread_.join();
  }
  DelayProxy(const DelayProxy&) = delete;
  DelayProxy& operator=(const DelayProxy&) = delete;

  std::uint16_t Port() const { return port_; }

 private:
  using Clock = std::chrono::steady_clock;
  using Socket = boost::asio::ip::tcp::socket;

  // One direction of one connection: reads into chunks stamped with their due time and
  // writes each when it is due, in order.
  struct Pipe : std::enable_shared_from_this<Pipe> {
    Pipe(std::shared_ptr<Socket> from, std::shared_ptr<Socket> to, std::chrono::microseconds delay)
        : from(std::move(from)), to(std::move(to)), delay(delay), timer(this->from->get_executor()) {}
    void Read() {
      auto buffer = std::make_shared<std::vector<char>>(16 * 1024);
      from->async_read_some(boost::asio::buffer(*buffer),
                            [self = shared_from_this(), buffer](const boost::system::error_code& ec, std::size_t n) {
                              if (ec) return self->Close();
                              buffer->resize(n);
                              self->queue.push_back({Clock::now() + self->delay, std::move(*buffer)});
                              if (self->queue.size() == 1) self->WriteNext();
                              self->Read();
                            });
    }
    void WriteNext() {
      if (queue.empty()) return;
      timer.expires_at(queue.front().due);
      timer.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
        if (ec) return;
        boost::asio::async_write(*self->to, boost::asio::buffer(self->queue.front().bytes),
                                 [self](const boost::system::error_code& ec, std::size_t) {
                                   if (ec) return self->Close();
                                   self->queue.pop_front();
                                   self->WriteNext();
                                 });
      });
    }
    void Close() {
      boost::system::error_code ignored;
      from->close(ignored);
      to->close(ignored);
      timer.cancel();
    }
    struct Chunk {
      Clock::time_point due;
      std::vector<char> bytes;
    };
    std::shared_ptr<Socket> from, to;
    std::chrono::microseconds delay;
    boost::asio::steady_timer timer;
    std::deque<Chunk> queue;
  };

  void Accept() {
    acceptor_.async_accept([this](const boost::system::error_code& ec, Socket client) {
      if (ec) return;
      auto down = std::make_shared<Socket>(std::move(client));
      auto up = std::make_shared<Socket>(io_);
      boost::system::error_code connect_error;
      up->connect({boost::asio::ip::make_address(upstream_host_), upstream_port_}, connect_error);
      if (!connect_error) {
        for (Socket* s : {down.get(), up.get()}) s->set_option(boost::asio::ip::tcp::no_delay(true));
        auto to_server = std::make_shared<Pipe>(down, up, delay_);
        auto to_client = std::make_shared<Pipe>(up, down, delay_);
        pipes_.push_back(to_server);
        pipes_.push_back(to_client);
        to_server->Read();
        to_client->Read();
      }
      Accept();
    });
  }

  std::string upstream_host_;
  std::uint16_t upstream_port_;
  std::chrono::microseconds delay_;
  boost::asio::io_context io_;
  std::optional<boost::asio::executor_work_guard<boost::asio::io_context::executor_type>> work_{io_.get_executor()};
  boost::asio::ip::tcp::acceptor acceptor_{io_};
  std::uint16_t port_ = 0;
  std::vector<std::shared_ptr<Pipe>> pipes_;
  std::thread thread_;
};

}  // namespace sortie::testing
