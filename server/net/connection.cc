#include "server/net/connection.h"

namespace sortie::server {

namespace asio = boost::asio;
using asio::ip::tcp;

Connection::Connection(ConnectionId id, tcp::socket socket, Handler& handler, ConnectionLimits limits)
    : id_(id),
      socket_(std::move(socket)),
      handler_(handler),
      limits_(limits),
      reader_(limits.max_frame_bytes),
      last_receive_(std::chrono::steady_clock::now()),
      flush_deadline_(socket_.get_executor()) {
  boost::system::error_code ec;
  const tcp::endpoint remote = socket_.remote_endpoint(ec);
  peer_ = ec ? std::string("unknown") : remote.address().to_string() + ":" + std::to_string(remote.port());
  // Snapshots and inputs are small and latency-bound: no Nagle batching.
  socket_.set_option(tcp::no_delay(true), ec);
}

void Connection::Start() { ReadMore(); }

void Connection::ReadMore() {
  socket_.async_read_some(asio::buffer(read_buffer_), [self = shared_from_this()](const boost::system::error_code& ec,
                                                                                  std::size_t n) {
    if (self->closed_) return;
    if (ec) {
      self->Close(ec == asio::error::eof ? "peer closed the connection" : "read failed: " + ec.message());
      return;
    }
    self->stats_.bytes_received += n;
    self->last_receive_ = std::chrono::steady_clock::now();
    self->reader_.Append(self->read_buffer_.data(), n);
    while (!self->closed_) {
      auto frame = self->reader_.Next();
      if (!frame) {
        self->Fail(frame.error() == wire::FrameError::kTooLarge ? v1::ERROR_CODE_FRAME_TOO_LARGE
                                                                 : v1::ERROR_CODE_MALFORMED_FRAME,
                   std::string(wire::Describe(frame.error())) + " (maximum " +
                       std::to_string(self->limits_.max_frame_bytes) + " bytes)");
        return;
      }
      if (!*frame) break;
      ++self->stats_.frames_received;
      self->handler_.OnFrame(*self, **frame);
    }
    // A connection closing after a fatal reply stops reading; what it sent next is moot.
    if (!self->closed_ && !self->close_after_flush_) self->ReadMore();
  });
}

void Connection::SendReliable(Frame frame) {
  if (closed_ || close_after_flush_) return;
  reliable_bytes_ += frame->size();
  if (reliable_bytes_ > limits_.max_queued_bytes) {
    // The client is not reading. Drop what it would never get and tell it why.
    reliable_.clear();
    reliable_bytes_ = 0;
    snapshot_.reset();
    own_state_.reset();
    Fail(v1::ERROR_CODE_QUEUE_OVERFLOW,
         "client did not read: more than " + std::to_string(limits_.max_queued_bytes) + " bytes queued");
    return;
  }
  reliable_.push_back(std::move(frame));
  WriteMore();
}

void Connection::SendSnapshot(Frame frame) {
  if (closed_ || close_after_flush_) return;
  if (snapshot_) ++stats_.snapshots_replaced;
  snapshot_ = std::move(frame);
  WriteMore();
}

void Connection::SendOwnState(Frame frame) {
  if (closed_ || close_after_flush_) return;
  if (own_state_) ++stats_.own_states_replaced;
  own_state_ = std::move(frame);
  WriteMore();
}

void Connection::Fail(v1::ErrorCode code, const std::string& message, std::uint32_t request_id) {
  if (closed_ || close_after_flush_) return;
  v1::ServerMessage m;
  m.set_request_id(request_id);
  m.mutable_error()->set_code(code);
  m.mutable_error()->set_message(message);
  m.mutable_error()->set_fatal(true);
  reliable_.push_back(std::make_shared<const std::string>(wire::EncodeFrame(m)));
  CloseAfterFlush(v1::ErrorCode_Name(code) + ": " + message);
}

void Connection::CloseAfterFlush(const std::string& reason) {
  if (closed_ || close_after_flush_) return;
  close_after_flush_ = true;
  close_reason_ = reason;
  snapshot_.reset();
  own_state_.reset();
  // A peer that does not read must not keep the connection forever.
  flush_deadline_.expires_after(std::chrono::seconds(1));
  flush_deadline_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
    if (!ec) self->Close(self->close_reason_ + " (flush timed out)");
  });
  WriteMore();
}

void Connection::WriteMore() {
  if (writing_ || closed_) return;
  // Everything reliable first, in order, then the newest snapshot and own state, in one
  // gathered write.
  in_flight_.clear();
  while (!reliable_.empty()) {
    reliable_bytes_ -= reliable_.front()->size();
    in_flight_.push_back(std::move(reliable_.front()));
    reliable_.pop_front();
  }
  if (snapshot_) {
    in_flight_.push_back(std::move(snapshot_));
    snapshot_.reset();
    ++stats_.snapshots_sent;
  }
  if (own_state_) {
    in_flight_.push_back(std::move(own_state_));
    own_state_.reset();
    ++stats_.own_states_sent;
  }
  if (in_flight_.empty()) {
    if (close_after_flush_) Close(close_reason_);
    return;
  }
  std::vector<asio::const_buffer> buffers;
  buffers.reserve(in_flight_.size());
  for (const Frame& f : in_flight_) buffers.emplace_back(asio::buffer(*f));
  writing_ = true;
  asio::async_write(socket_, buffers, [self = shared_from_this()](const boost::system::error_code& ec, std::size_t n) {
    self->writing_ = false;
    if (self->closed_) return;
    if (ec) {
      self->Close("write failed: " + ec.message());
      return;
    }
    self->stats_.bytes_sent += n;
    self->WriteMore();
  });
}

void Connection::Close(const std::string& reason) {
  if (closed_) return;
  closed_ = true;
  flush_deadline_.cancel();
  boost::system::error_code ignored;
  socket_.shutdown(tcp::socket::shutdown_both, ignored);
  socket_.close(ignored);
  reliable_.clear();
  snapshot_.reset();
  own_state_.reset();
  handler_.OnClosed(*this, reason);
}

}  // namespace sortie::server
