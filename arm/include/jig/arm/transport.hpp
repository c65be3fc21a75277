#pragma once
// Byte transport under the bus: a serial port (Boost.Asio; real USB adapter
// or `jig sim`'s pty) or anything else that moves bytes with read timeouts.
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace jig::arm {

enum class IoStatus { ok, timeout, closed };

struct IoResult {
  IoStatus status = IoStatus::ok;
  std::size_t bytes = 0;
  std::string cause;  // for closed: the system's message
};

class Transport {
 public:
  virtual ~Transport() = default;
  virtual IoResult write(std::span<const std::uint8_t> bytes) = 0;
  // Waits at most `timeout` for at least one byte.
  virtual IoResult read_some(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) = 0;
  virtual void discard_input() = 0;  // drops bytes received and not yet read
};

constexpr unsigned kDefaultBaud = 1000000;

// Opens `device` (8N1, raw, no flow control) at `baud`. Read timeouts use a
// steady_timer. Throws DeviceError naming the device when it cannot be opened.
std::unique_ptr<Transport> open_serial(const std::string& device, unsigned baud = kDefaultBaud);

}  // namespace jig::arm
