#pragma once
// Simulated AX-12A servos: control table (EEPROM/RAM), motion toward the goal
// at the moving speed, Moving flag, status packets after the return delay,
// angle-limit/range/checksum/instruction error bits, alarms (overload,
// overheating, input voltage) by fault injection, and dropped/corrupted
// replies. BusSim handles bytes; PtySim serves it on a pseudo-terminal.
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "jig/arm/control_table.hpp"
#include "jig/arm/parser.hpp"
#include "jig/arm/protocol.hpp"
#include "jig/arm/transport.hpp"

namespace jig::arm {

// An alarm injected into one servo: after it has accepted `after_goals` goal
// positions it stalls (stops moving, load at maximum) with `error_bit` set;
// if the servo's Shutdown register has that bit, its torque turns off.
struct SimFault {
  std::uint8_t id = 0;
  std::uint8_t error_bit = kOverload;
  int after_goals = 0;
};

struct SimOptions {
  std::vector<std::uint8_t> ids{1, 2, 3, 4, 5};
  double drop = 0.0;        // probability that a reply is not sent
  double corrupt = 0.0;     // probability that one byte of a reply is flipped
  std::uint64_t seed = 1;   // fault injection is reproducible
  double time_scale = 1.0;  // simulated motion runs this many times faster than wall time
  bool return_delay = true; // wait the Return Delay Time before replying (PtySim)
  std::vector<SimFault> faults;
};

class ServoSim {
 public:
  explicit ServoSim(std::uint8_t id);
  std::uint8_t id() const { return table_[reg::id]; }
  // Simulated motion over dt [s].
  void advance(double dt_s);
  // Executes an instruction addressed to this servo (unicast or broadcast)
  // and returns the status packet it sends, if any (status return level,
  // broadcast and SYNC_WRITE rules applied).
  std::optional<Bytes> handle(const Packet& p, bool checksum_ok);
  // One servo's segment of a SYNC_WRITE (no reply).
  void sync_write(std::uint8_t address, std::span<const std::uint8_t> data);
  void set_fault(const SimFault& f) { fault_ = f; }

  int read(std::uint8_t address, std::uint8_t size) const;  // table value
  double position() const { return position_; }               // [units], continuous
  int goal() const { return read(reg::goal_position, 2); }
  bool moving() const { return table_[reg::moving] != 0; }
  double return_delay_s() const { return table_[reg::return_delay] * 2e-6; }
  int goals_accepted() const { return goals_accepted_; }
  std::uint8_t alarm() const { return alarm_; }

 private:
  // Writes data at address after checking access and ranges; returns error bits.
  std::uint8_t write(std::uint8_t address, std::span<const std::uint8_t> data);
  void refresh_present();
  std::uint8_t status_error(std::uint8_t instruction_errors) const {
    return static_cast<std::uint8_t>(alarm_ | instruction_errors | (angle_error_ ? kAngleLimit : 0));
  }

  std::array<std::uint8_t, kControlTableSize> table_{};
  double position_ = 512.0;
  std::optional<Bytes> pending_;  // REG_WRITE params (address + data)
  std::optional<SimFault> fault_;
  int goals_accepted_ = 0;
  std::uint8_t alarm_ = 0;  // persistent alarm bits
  bool angle_error_ = false;  // last goal was outside the angle limits (cleared by a valid goal)
};

struct SimStats {
  std::size_t packets = 0, bad_checksums = 0, replies = 0, dropped = 0, corrupted = 0;
};

// Reply bytes due after `delay_s` (the replying servo's return delay).
struct SimReply {
  Bytes bytes;
  double delay_s = 0.0;
};

class BusSim {
 public:
  explicit BusSim(const SimOptions& options);
  // Bytes from the host; returns the replies to put on the wire, in order.
  std::vector<SimReply> receive(std::span<const std::uint8_t> bytes);
  // Advances every servo by wall time dt [s] (scaled by time_scale).
  void advance_wall(double dt_wall_s);
  ServoSim* servo(std::uint8_t id);
  std::vector<ServoSim>& servos() { return servos_; }
  const SimStats& stats() const { return stats_; }
  double simulated_time_s() const { return sim_time_s_; }
  // Optional observer: every received packet and every reply (JSON lines, "sim_t" = simulated time [s]).
  std::function<void(const std::string& jsonl)> log;

 private:
  SimOptions options_;
  std::vector<ServoSim> servos_;
  PacketParser parser_{StreamKind::instruction};
  std::mt19937_64 rng_;
  SimStats stats_;
  double sim_time_s_ = 0.0;
};

// Serves a BusSim on a pseudo-terminal (openpty; the slave is put in raw mode
// and kept open, so clients may come and go).
class PtySim {
 public:
  explicit PtySim(const SimOptions& options);  // throws DeviceError if openpty fails
  ~PtySim();
  PtySim(const PtySim&) = delete;
  PtySim& operator=(const PtySim&) = delete;
  const std::string& path() const { return path_; }  // e.g. /dev/pts/7
  // Serves until `stop` becomes true (checked every few milliseconds).
  void serve(const std::atomic<bool>& stop);
  BusSim& bus() { return bus_; }

 private:
  BusSim bus_;
  int master_ = -1, slave_ = -1;
  std::string path_;
  bool return_delay_;
};

// An in-process bus: a Transport whose far end is a BusSim (no pty, no
// return delay; replies are available at once, a dropped one times out at
// once). Motion advances with wall time, scaled.
class SimTransport final : public Transport {
 public:
  explicit SimTransport(const SimOptions& options) : bus_(options) {}
  IoResult write(std::span<const std::uint8_t> bytes) override;
  IoResult read_some(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout) override;
  void discard_input() override { pending_.clear(); }
  BusSim& bus() { return bus_; }
  bool closed = false;  // set to simulate a lost port

 private:
  void tick();
  BusSim bus_;
  Bytes pending_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// Parses "1,2,3" or "1-5" (or a mix); throws InputError naming `what`.
std::vector<std::uint8_t> parse_id_list(const std::string& text, const std::string& what);
// Parses "ID:overload@N" (also overheating, voltage); throws InputError.
SimFault parse_fault(const std::string& text);

}  // namespace jig::arm
