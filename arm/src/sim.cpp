#include "jig/arm/sim.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <thread>

#include "jig/arm/error.hpp"
#include "jig/core/error.hpp"

namespace jig::arm {

namespace {
constexpr double kUnitsPerDeg = 1.0 / kDegPerUnit;
// Speed [units/s] for a Moving Speed register value (0 = the maximum, no control).
double units_per_s(int speed_reg) {
  const int joint_speed = speed_reg & 0x3FF;  // bit 10 is the wheel-mode direction
  const double rpm = joint_speed == 0 ? kMaxRpm : std::min(kMaxRpm, joint_speed * kRpmPerSpeedUnit);
  return rpm * 6.0 * kUnitsPerDeg;  // rpm -> deg/s -> units/s
}
}  // namespace

ServoSim::ServoSim(std::uint8_t id) {
  for (const auto& e : ax12a_control_table()) {
    table_[e.address] = lo(e.initial);
    if (e.size == 2) table_[e.address + 1] = hi(e.initial);
  }
  table_[reg::id] = id;
  refresh_present();
}

int ServoSim::read(std::uint8_t address, std::uint8_t size) const {
  if (size == 2) return word(table_[address], table_[address + 1]);
  return table_[address];
}

void ServoSim::refresh_present() {
  const int pos = std::clamp(static_cast<int>(std::lround(position_)), 0, 1023);
  table_[reg::present_position] = lo(pos);
  table_[reg::present_position + 1] = hi(pos);
  const bool stalled = fault_ && (alarm_ & fault_->error_bit);
  const bool is_moving = table_[reg::torque_enable] && !stalled && std::abs(position_ - goal()) > 1e-9;
  table_[reg::moving] = (is_moving || stalled) ? 1 : 0;
  const int speed = is_moving ? (read(reg::moving_speed, 2) & 0x3FF) : 0;
  table_[reg::present_speed] = lo(speed);
  table_[reg::present_speed + 1] = hi(speed);
  const int load = stalled ? 1023 : 0;
  table_[reg::present_load] = lo(load);
  table_[reg::present_load + 1] = hi(load);
  table_[reg::present_voltage] = (alarm_ & kInputVoltage) ? table_[reg::max_voltage] + 10 : 120;
  table_[reg::present_temperature] =
      (alarm_ & kOverheating) ? static_cast<std::uint8_t>(table_[reg::temperature_limit] + 1) : 32;
  table_[reg::registered] = pending_ ? 1 : 0;
}

void ServoSim::advance(double dt_s) {
  const bool stalled = fault_ && (alarm_ & fault_->error_bit);
  if (table_[reg::torque_enable] && !stalled && dt_s > 0) {
    const double target = goal();
    const double step = units_per_s(read(reg::moving_speed, 2)) * dt_s;
    const double d = target - position_;
    position_ = std::abs(d) <= step ? target : position_ + std::copysign(step, d);
  }
  refresh_present();
}

std::uint8_t ServoSim::write(std::uint8_t address, std::span<const std::uint8_t> data) {
  const std::size_t end = std::size_t{address} + data.size();
  if (data.empty() || end > kControlTableSize) return kRange;
  auto value_after = [&](const ControlEntry& e) {
    int v = 0;
    for (int k = e.size - 1; k >= 0; --k) {
      const std::size_t a = e.address + static_cast<std::size_t>(k);
      const std::uint8_t b = (a >= address && a < end) ? data[a - address] : table_[a];
      v = (v << 8) | b;
    }
    return v;
  };
  bool goal_written = false;
  int new_goal = 0;
  for (const auto& e : ax12a_control_table()) {
    const std::size_t e_end = std::size_t{e.address} + e.size;
    if (e_end <= address || e.address >= end) continue;  // not touched
    const int v = value_after(e);
    if (e.access == Access::read) return kRange;
    if (v < e.min || v > e.max) return kRange;
    if (e.eeprom && table_[reg::lock]) return kRange;
    if (e.address == reg::goal_position) {
      goal_written = true;
      new_goal = v;
    }
  }
  if (goal_written) {
    const int cw = read(reg::cw_angle_limit, 2), ccw = read(reg::ccw_angle_limit, 2);
    const bool joint_mode = !(cw == 0 && ccw == 0);
    angle_error_ = joint_mode && (new_goal < cw || new_goal > ccw);
    if (angle_error_) return kAngleLimit;
  }
  std::copy(data.begin(), data.end(), table_.begin() + address);
  if (goal_written) {
    ++goals_accepted_;
    if (fault_ && goals_accepted_ > fault_->after_goals) {
      alarm_ |= fault_->error_bit;
      if (table_[reg::shutdown] & fault_->error_bit) table_[reg::torque_enable] = 0;
    }
    if (!(alarm_ & table_[reg::shutdown])) table_[reg::torque_enable] = 1;  // writing a goal enables torque
  }
  refresh_present();
  return 0;
}

void ServoSim::sync_write(std::uint8_t address, std::span<const std::uint8_t> data) { (void)write(address, data); }

std::optional<Bytes> ServoSim::handle(const Packet& p, bool checksum_ok) {
  const bool broadcast = p.id == kBroadcastId;
  const int level = table_[reg::status_return_level];
  const std::uint8_t my_id = id();
  auto reply = [&](std::uint8_t errors, std::span<const std::uint8_t> params, bool is_read_or_ping,
                   bool is_ping) -> std::optional<Bytes> {
    if (broadcast) return std::nullopt;
    if (!is_ping && (level == 0 || (level == 1 && !is_read_or_ping))) return std::nullopt;
    return encode_status(my_id, status_error(errors), params);
  };
  refresh_present();
  if (!checksum_ok) return reply(kChecksum, {}, false, false);
  switch (p.code) {
    case static_cast<std::uint8_t>(Instruction::ping):
      return reply(0, {}, true, true);
    case static_cast<std::uint8_t>(Instruction::read): {
      if (p.params.size() != 2) return reply(kInstruction, {}, true, false);
      const std::size_t a = p.params[0], n = p.params[1];
      if (n == 0 || a + n > kControlTableSize) return reply(kRange, {}, true, false);
      return reply(0, std::span(table_).subspan(a, n), true, false);
    }
    case static_cast<std::uint8_t>(Instruction::write): {
      if (p.params.size() < 2) return reply(kInstruction, {}, false, false);
      const std::uint8_t err = write(p.params[0], std::span(p.params).subspan(1));
      return reply(err, {}, false, false);
    }
    case static_cast<std::uint8_t>(Instruction::reg_write): {
      if (p.params.size() < 2) return reply(kInstruction, {}, false, false);
      const std::size_t end = std::size_t{p.params[0]} + p.params.size() - 1;
      if (end > kControlTableSize) return reply(kRange, {}, false, false);
      pending_ = p.params;
      refresh_present();
      return reply(0, {}, false, false);
    }
    case static_cast<std::uint8_t>(Instruction::action): {
      if (!pending_) return reply(kInstruction, {}, false, false);
      const Bytes params = std::move(*pending_);
      pending_.reset();
      const std::uint8_t err = write(params[0], std::span(params).subspan(1));
      return reply(err, {}, false, false);
    }
    case static_cast<std::uint8_t>(Instruction::reset): {
      auto r = reply(0, {}, false, false);
      *this = ServoSim(1);  // factory defaults: id 1, 1 Mbps
      return r;
    }
    default:  // unknown, or SYNC_WRITE sent to one id
      return reply(kInstruction, {}, false, false);
  }
}

BusSim::BusSim(const SimOptions& options) : options_(options), rng_(options.seed) {
  for (auto id : options.ids) servos_.emplace_back(id);
  for (const auto& f : options.faults)
    if (auto* s = servo(f.id)) s->set_fault(f);
}

ServoSim* BusSim::servo(std::uint8_t id) {
  for (auto& s : servos_)
    if (s.id() == id) return &s;
  return nullptr;
}

void BusSim::advance_wall(double dt_wall_s) {
  const double dt = dt_wall_s * options_.time_scale;
  sim_time_s_ += dt;
  for (auto& s : servos_) s.advance(dt);
}

std::vector<SimReply> BusSim::receive(std::span<const std::uint8_t> bytes) {
  std::vector<SimReply> out;
  parser_.feed(bytes);
  while (auto frame = parser_.next()) {
    const Packet& p = frame->packet;
    if (frame->checksum_ok) ++stats_.packets;
    else ++stats_.bad_checksums;
    if (log) {
      nlohmann::json j{{"sim_t", sim_time_s_}, {"rx", hex(encode(p))}, {"checksum_ok", frame->checksum_ok}};
      if (frame->checksum_ok) j["desc"] = describe_instruction(p);
      log(j.dump());
    }
    if (!frame->checksum_ok) {
      if (p.id == kBroadcastId) continue;
      if (auto* s = servo(p.id))
        if (auto r = s->handle(p, false)) out.push_back({std::move(*r), s->return_delay_s()});
      continue;
    }
    if (p.id == kBroadcastId && p.code == static_cast<std::uint8_t>(Instruction::sync_write)) {
      if (p.params.size() < 2 || p.params[1] == 0) continue;
      const std::size_t n = p.params[1] + 1u;
      if ((p.params.size() - 2) % n != 0) continue;  // malformed: servos ignore it
      for (std::size_t i = 2; i + n <= p.params.size(); i += n)
        if (auto* s = servo(p.params[i])) s->sync_write(p.params[0], std::span(p.params).subspan(i + 1, n - 1));
      continue;
    }
    if (p.id == kBroadcastId) {
      for (auto& s : servos_) (void)s.handle(p, true);
      continue;
    }
    ServoSim* s = servo(p.id);
    if (!s) continue;  // nobody answers
    auto r = s->handle(p, true);
    if (!r) continue;
    SimReply reply{std::move(*r), s->return_delay_s()};
    std::uniform_real_distribution<double> u(0.0, 1.0);
    bool dropped = false, corrupted = false;
    if (options_.drop > 0 && u(rng_) < options_.drop) {
      dropped = true;
    } else if (options_.corrupt > 0 && u(rng_) < options_.corrupt) {
      corrupted = true;
      std::uniform_int_distribution<std::size_t> at(0, reply.bytes.size() - 1);
      std::uniform_int_distribution<int> mask(1, 255);
      reply.bytes[at(rng_)] ^= static_cast<std::uint8_t>(mask(rng_));
    }
    if (log)
      log(nlohmann::json{{"sim_t", sim_time_s_}, {"tx", hex(reply.bytes)}, {"dropped", dropped}, {"corrupted", corrupted}}
              .dump());
    if (dropped) {
      ++stats_.dropped;
      continue;
    }
    if (corrupted) ++stats_.corrupted;
    ++stats_.replies;
    out.push_back(std::move(reply));
  }
  return out;
}

PtySim::PtySim(const SimOptions& options) : bus_(options), return_delay_(options.return_delay) {
  char name[256] = {};
  termios tio{};
  ::cfmakeraw(&tio);
  ::cfsetispeed(&tio, B1000000);
  ::cfsetospeed(&tio, B1000000);
  if (::openpty(&master_, &slave_, name, &tio, nullptr) != 0)
    throw DeviceError(fmt::format("openpty failed: {}", std::strerror(errno)));
  path_ = name;
  const int flags = ::fcntl(master_, F_GETFL);
  ::fcntl(master_, F_SETFL, flags | O_NONBLOCK);
}

PtySim::~PtySim() {
  if (master_ >= 0) ::close(master_);
  if (slave_ >= 0) ::close(slave_);
}

void PtySim::serve(const std::atomic<bool>& stop) {
  using clock = std::chrono::steady_clock;
  auto last = clock::now();
  auto tick = [&] {
    const auto now = clock::now();
    bus_.advance_wall(std::chrono::duration<double>(now - last).count());
    last = now;
  };
  std::uint8_t buf[512];
  while (!stop.load()) {
    pollfd pfd{master_, POLLIN, 0};
    const int r = ::poll(&pfd, 1, 2);
    tick();
    if (r <= 0 || !(pfd.revents & POLLIN)) continue;
    const ssize_t n = ::read(master_, buf, sizeof buf);
    if (n <= 0) continue;
    const auto received = clock::now();
    for (auto& reply : bus_.receive(std::span(buf, static_cast<std::size_t>(n)))) {
      // The delay runs from the end of the instruction packet, as on the servo.
      if (return_delay_ && reply.delay_s > 0)
        std::this_thread::sleep_until(received + std::chrono::duration_cast<clock::duration>(
                                                     std::chrono::duration<double>(reply.delay_s)));
      std::size_t off = 0;
      while (off < reply.bytes.size()) {
        const ssize_t w = ::write(master_, reply.bytes.data() + off, reply.bytes.size() - off);
        if (w <= 0) break;  // nobody listening: the bytes are lost, as on a bus
        off += static_cast<std::size_t>(w);
      }
      tick();
    }
  }
}

std::vector<std::uint8_t> parse_id_list(const std::string& text, const std::string& what) {
  std::vector<std::uint8_t> ids;
  auto bad = [&](const std::string& why) -> std::vector<std::uint8_t> {
    throw InputError(fmt::format("{}: \"{}\": {}", what, text, why));
  };
  auto num = [&](const std::string& s) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos) bad("expected ids like 1,2,3 or 1-5");
    const long v = std::stol(s.size() > 4 ? "9999" : s);
    if (v > kMaxId) bad(fmt::format("id {} out of range 0..{}", s, kMaxId));
    return static_cast<std::uint8_t>(v);
  };
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, comma - start);
    const std::size_t dash = item.find('-');
    if (dash == std::string::npos) {
      ids.push_back(num(item));
    } else {
      const auto a = num(item.substr(0, dash)), b = num(item.substr(dash + 1));
      if (a > b) bad(fmt::format("range {} is empty", item));
      for (int i = a; i <= b; ++i) ids.push_back(static_cast<std::uint8_t>(i));
    }
    start = comma + 1;
  }
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) bad("an id is listed twice");
  return ids;
}

SimFault parse_fault(const std::string& text) {
  // ID:KIND@N
  const auto colon = text.find(':'), at = text.find('@');
  if (colon == std::string::npos || at == std::string::npos || at < colon)
    throw InputError(fmt::format("--fault: \"{}\": expected ID:overload@N (or overheating, voltage)", text));
  SimFault f;
  f.id = parse_id_list(text.substr(0, colon), "--fault id").at(0);
  const std::string kind = text.substr(colon + 1, at - colon - 1);
  if (kind == "overload") f.error_bit = kOverload;
  else if (kind == "overheating") f.error_bit = kOverheating;
  else if (kind == "voltage") f.error_bit = kInputVoltage;
  else throw InputError(fmt::format("--fault: \"{}\": unknown alarm \"{}\" (overload, overheating, voltage)", text, kind));
  const std::string n = text.substr(at + 1);
  if (n.empty() || n.size() > 6 || n.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(fmt::format("--fault: \"{}\": expected a goal count after @, got \"{}\"", text, n));
  f.after_goals = std::stoi(n);
  return f;
}

}  // namespace jig::arm

namespace jig::arm {

void SimTransport::tick() {
  const auto now = std::chrono::steady_clock::now();
  bus_.advance_wall(std::chrono::duration<double>(now - last_).count());
  last_ = now;
}

IoResult SimTransport::write(std::span<const std::uint8_t> bytes) {
  if (closed) return {IoStatus::closed, 0, "simulated port lost"};
  tick();
  for (auto& r : bus_.receive(bytes)) pending_.insert(pending_.end(), r.bytes.begin(), r.bytes.end());
  return {IoStatus::ok, bytes.size(), {}};
}

IoResult SimTransport::read_some(std::span<std::uint8_t> buffer, std::chrono::microseconds) {
  if (closed) return {IoStatus::closed, 0, "simulated port lost"};
  tick();
  if (pending_.empty()) return {IoStatus::timeout, 0, {}};
  const std::size_t n = std::min(buffer.size(), pending_.size());
  std::copy(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n), buffer.begin());
  pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(n));
  return {IoStatus::ok, n, {}};
}

}  // namespace jig::arm
