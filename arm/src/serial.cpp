// Serial port through Boost.Asio: synchronous writes, reads with a
// steady_timer deadline (the port's read is cancelled when it fires).
#include <fmt/core.h>
#include <termios.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/serial_port.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <optional>

#include "jig/arm/transport.hpp"
#include "jig/arm/error.hpp"

namespace jig::arm {

namespace {
namespace asio = boost::asio;

class SerialTransport final : public Transport {
 public:
  SerialTransport(const std::string& device, unsigned baud) : port_(io_), timer_(io_) {
    boost::system::error_code ec;
    port_.open(device, ec);
    if (ec) throw DeviceError(fmt::format("{}: cannot open serial port ({})", device, ec.message()));
    using sp = asio::serial_port_base;
    port_.set_option(sp::baud_rate(baud), ec);
    if (ec) throw DeviceError(fmt::format("{}: cannot set {} baud ({})", device, baud, ec.message()));
    port_.set_option(sp::character_size(8), ec);
    if (!ec) port_.set_option(sp::parity(sp::parity::none), ec);
    if (!ec) port_.set_option(sp::stop_bits(sp::stop_bits::one), ec);
    if (!ec) port_.set_option(sp::flow_control(sp::flow_control::none), ec);
    if (ec) throw DeviceError(fmt::format("{}: cannot configure 8N1 ({})", device, ec.message()));
  }

  IoResult write(std::span<const std::uint8_t> bytes) override {
    boost::system::error_code ec;
    const std::size_t n = asio::write(port_, asio::buffer(bytes.data(), bytes.size()), ec);
    if (ec) return {IoStatus::closed, n, ec.message()};
    return {IoStatus::ok, n, {}};
  }

  IoResult read_some(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) override {
    io_.restart();
    std::optional<boost::system::error_code> read_ec;
    std::size_t n = 0;
    bool timed_out = false;
    port_.async_read_some(asio::buffer(buffer.data(), buffer.size()),
                          [&](const boost::system::error_code& ec, std::size_t got) {
                            read_ec = ec;
                            n = got;
                            timer_.cancel();
                          });
    timer_.expires_after(timeout);
    timer_.async_wait([&](const boost::system::error_code& ec) {
      if (!ec && !read_ec) {
        timed_out = true;
        boost::system::error_code ignored;
        port_.cancel(ignored);
      }
    });
    io_.run();
    if (read_ec && !*read_ec) return {IoStatus::ok, n, {}};
    if (timed_out) return {IoStatus::timeout, 0, {}};
    return {IoStatus::closed, 0, read_ec ? read_ec->message() : "read failed"};
  }

  void discard_input() override { ::tcflush(port_.native_handle(), TCIFLUSH); }

 private:
  asio::io_context io_;
  asio::serial_port port_;
  asio::steady_timer timer_;
};
}  // namespace

std::unique_ptr<Transport> open_serial(const std::string& device, unsigned baud) {
  return std::make_unique<SerialTransport>(device, baud);
}

}  // namespace jig::arm
