#include "jig/arm/executor.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "jig/arm/control_table.hpp"

namespace jig::arm {

namespace {
using clock = std::chrono::steady_clock;
constexpr int kMaxGoalResends = 3;
constexpr int kStallPolls = 3;        // gripper unchanged this many polls while closing: it holds the object
constexpr int kStallUnits = 1;        // "unchanged" [position units]
constexpr std::uint8_t kPollAddress = reg::goal_position;                      // 30
constexpr std::uint8_t kPollLength = reg::moving - reg::goal_position + 1;     // 30..46: 17 bytes

struct Poll {
  int goal, present, load, voltage, temperature, moving;
};
Poll decode_poll(const Bytes& d) {
  auto at = [&](std::uint8_t a) { return d[a - kPollAddress]; };
  return {word(at(reg::goal_position), at(reg::goal_position + 1)),
          word(at(reg::present_position), at(reg::present_position + 1)),
          word(at(reg::present_load), at(reg::present_load + 1)), at(reg::present_voltage), at(reg::present_temperature),
          at(reg::moving)};
}

std::vector<SyncEntry> goal_entries(const ArmConfig& arm, const std::array<int, kServos>& goal,
                                    const std::array<int, kServos>& speed) {
  std::vector<SyncEntry> e;
  const auto ids = arm.servo_ids();
  for (std::size_t i = 0; i < kServos; ++i)
    e.push_back({ids[i], {lo(goal[i]), hi(goal[i]), lo(speed[i]), hi(speed[i])}});
  return e;
}

std::string step_name(const Trajectory&, const Waypoint& w) {
  return w.move < 0 ? w.phase : fmt::format("move {} {}", w.move + 1, w.phase);
}
}  // namespace

ExecReport execute(const Trajectory& traj, const ArmConfig& arm, Bus& bus, ExecLog* log) {
  const auto t0 = clock::now();
  ExecReport rep;
  rep.moves = traj.moves;
  rep.steps_total = static_cast<int>(traj.steps.size());
  auto emit = [&](nlohmann::json j) {
    if (log) log->write(std::move(j));
  };
  bus.log = [&](const nlohmann::json& j) { emit(j); };
  const auto ids = arm.servo_ids();
  bool have_present = false;

  auto finish = [&]() {
    rep.wall_s = std::chrono::duration<double>(clock::now() - t0).count();
    rep.bus = bus.stats();
    emit({{"type", "end"}, {"status", rep.status == ExecStatus::done ? "done" : "stopped"}, {"reason", rep.reason},
          {"servo", rep.servo ? nlohmann::json(*rep.servo) : nlohmann::json()}, {"steps_done", rep.steps_done},
          {"steps_total", rep.steps_total}, {"nominal_motion_s", rep.nominal_motion_s}, {"wall_s", rep.wall_s},
          {"commands", rep.bus.commands}, {"retries", rep.bus.retries}, {"timeouts", rep.bus.timeouts}});
    bus.log = nullptr;
    return rep;
  };
  auto stop = [&](std::optional<std::uint8_t> servo, std::string reason, bool port_lost) {
    rep.status = ExecStatus::stopped;
    rep.servo = servo;
    rep.reason = std::move(reason);
    emit({{"type", "stop"}, {"servo", servo ? nlohmann::json(*servo) : nlohmann::json()}, {"reason", rep.reason},
          {"mode", arm.bus.on_stop == StopMode::torque_off ? "torque_off" : "hold"}});
    if (!port_lost) {
      // One broadcast reaches every servo at once; then each one is asked (and answers, where it can).
      const int retries = bus.options().retries;
      bus.options().retries = 0;
      if (arm.bus.on_stop == StopMode::torque_off) {
        const std::uint8_t off[] = {0};
        bus.transact(encode_write(kBroadcastId, reg::torque_enable, off), kBroadcastId, false, 0);
        for (auto id : ids) bus.write(id, reg::torque_enable, off);
      } else if (have_present) {
        std::vector<SyncEntry> hold;
        for (std::size_t i = 0; i < kServos; ++i)
          hold.push_back({ids[i], {lo(rep.last_present[i]), hi(rep.last_present[i])}});
        bus.sync_write(reg::goal_position, 2, hold);
      }
      bus.options().retries = retries;
    }
    return finish();
  };
  auto failed = [&](const BusResult& r) { return stop(r.id, r.cause, r.status == BusStatus::port_error); };
  auto alarm = [&](const BusResult& r, const std::string& when) {
    return stop(r.id, fmt::format("servo {}: {} ({})", r.id, describe_error(r.error), when), false);
  };

  // Probe: every servo answers, is an AX-12, and its alarms are clear.
  emit({{"type", "start"}, {"arm", arm.name}, {"servos", ids}, {"steps", rep.steps_total}, {"moves", rep.moves}});
  for (std::size_t i = 0; i < kServos; ++i) {
    const auto id = ids[i];
    auto r = bus.ping(id);
    if (!r.ok()) return failed(r);
    r = bus.read(id, reg::model_number, 2);
    if (!r.ok()) {
      if (r.status == BusStatus::timeout) r.cause += " (it answers PING: status return level 0? jig needs 1 or 2)";
      return failed(r);
    }
    const int model = word(r.data[0], r.data[1]);
    if (model != kAx12aModelNumber) emit({{"type", "warning"}, {"id", id}, {"what", fmt::format("model number {} is not an AX-12 (12)", model)}});
    r = bus.read(id, reg::status_return_level, 1);
    if (!r.ok()) return failed(r);
    if (r.data[0] < 2) {  // level 1: only READ and PING answer; the bus must not wait for WRITE replies
      emit({{"type", "warning"}, {"id", id}, {"what", fmt::format("status return level {}", r.data[0])}});
      bus.options().status_return_level = std::min<int>(bus.options().status_return_level, r.data[0]);
    }
    r = bus.read(id, kPollAddress, kPollLength);
    if (!r.ok()) return failed(r);
    if (r.error & kStopErrors) return alarm(r, "before the first motion");
    rep.last_present[i] = decode_poll(r.data).present;
  }
  have_present = true;
  for (auto id : ids) {
    const std::uint8_t on[] = {1};
    const auto r = bus.write(id, reg::torque_enable, on);
    if (!r.ok()) return failed(r);
    if (r.error & kStopErrors) return alarm(r, "torque on");
  }

  std::array<int, kServos> prev = rep.last_present;
  const auto poll_interval = std::chrono::duration<double, std::milli>(arm.bus.poll_interval_ms);
  for (std::size_t s = 0; s < traj.steps.size(); ++s) {
    const Waypoint& w = traj.steps[s];
    for (int i = 0; i < kServos; ++i) {  // last guard before the wire
      const auto [lo_lim, hi_lim] = position_limits(arm, i);
      const int g = w.goal[static_cast<std::size_t>(i)];
      if (g < lo_lim || g > hi_lim)
        return stop(ids[static_cast<std::size_t>(i)],
                    fmt::format("refusing goal {} outside {}..{} ({})", g, lo_lim, hi_lim, step_name(traj, w)), false);
    }
    const auto speed = step_speeds(arm, prev, w.goal);
    const double nominal = step_duration(arm, prev, w.goal);
    emit({{"type", "step"}, {"index", s}, {"move", w.move}, {"phase", w.phase}, {"goal", w.goal}, {"speed", speed},
          {"nominal_s", nominal}});
    const auto entries = goal_entries(arm, w.goal, speed);
    auto r = bus.sync_write(kPollAddress, 4, entries);
    ++rep.sync_writes;
    if (!r.ok()) return failed(r);
    const auto deadline = clock::now() + std::chrono::duration<double>(nominal * arm.bus.step_timeout_factor +
                                                                       arm.bus.step_timeout_margin_s);
    std::array<bool, kServos> arrived{};
    std::array<int, kServos> stall{};
    std::array<int, kServos> last = rep.last_present;
    int resends = 0;
    for (;;) {
      std::this_thread::sleep_for(poll_interval);
      bool resend = false;
      for (std::size_t i = 0; i < kServos; ++i) {
        if (arrived[i]) continue;
        r = bus.read(ids[i], kPollAddress, kPollLength);
        ++rep.polls;
        if (!r.ok()) return failed(r);
        const Poll p = decode_poll(r.data);
        rep.last_present[i] = p.present;
        if (r.error & kStopErrors)
          return alarm(r, fmt::format("{}: present {} goal {} load {} temperature {} C voltage {:.1f} V",
                                      step_name(traj, w), p.present, w.goal[i], p.load & 0x3FF, p.temperature,
                                      p.voltage / 10.0));
        if (p.goal != w.goal[i]) {
          resend = true;  // the broadcast was lost on the wire
          continue;
        }
        if (!p.moving && std::abs(p.present - w.goal[i]) <= arm.motion.arrive_tolerance) arrived[i] = true;
        if (w.closing && i == kArmJoints) {
          stall[i] = std::abs(p.present - last[i]) <= kStallUnits ? stall[i] + 1 : 0;
          if (stall[i] >= kStallPolls) arrived[i] = true;  // closed on the object
        }
        last[i] = p.present;
      }
      if (resend) {
        if (++resends > kMaxGoalResends) {
          std::size_t i = 0;
          while (arrived[i]) ++i;
          return stop(ids[i], fmt::format("servo {}: goal not taken after {} SYNC_WRITEs ({})", ids[i], resends,
                                          step_name(traj, w)), false);
        }
        ++rep.goal_resends;
        emit({{"type", "resend"}, {"index", s}});
        r = bus.sync_write(kPollAddress, 4, entries);
        ++rep.sync_writes;
        if (!r.ok()) return failed(r);
        continue;
      }
      if (std::all_of(arrived.begin(), arrived.end(), [](bool a) { return a; })) break;
      if (clock::now() > deadline) {
        std::size_t i = 0;
        while (arrived[i]) ++i;
        return stop(ids[i], fmt::format("servo {}: did not reach goal {} within {:.2f} s (present {}, {})", ids[i],
                                        w.goal[i], nominal * arm.bus.step_timeout_factor + arm.bus.step_timeout_margin_s,
                                        rep.last_present[i], step_name(traj, w)), false);
      }
    }
    prev = w.goal;
    if (w.closing) prev[kArmJoints] = rep.last_present[kArmJoints];
    rep.nominal_motion_s += nominal;
    ++rep.steps_done;
  }
  return finish();
}

std::vector<std::string> dry_run_lines(const Trajectory& traj, const ArmConfig& arm) {
  std::vector<std::string> out;
  auto packet = [&](const Bytes& b) {
    out.push_back(fmt::format("{}    {}", hex(b), describe_instruction(*decode_exact(b, StreamKind::instruction))));
  };
  const auto ids = arm.servo_ids();
  out.push_back("# probe");
  for (auto id : ids) {
    packet(encode_ping(id));
    packet(encode_read(id, reg::model_number, 2));
    packet(encode_read(id, reg::status_return_level, 1));
    packet(encode_read(id, kPollAddress, kPollLength));
  }
  out.push_back("# torque on");
  for (auto id : ids) {
    const std::uint8_t on[] = {1};
    packet(encode_write(id, reg::torque_enable, on));
  }
  std::array<int, kServos> prev = traj.steps.empty() ? std::array<int, kServos>{} : traj.steps.front().goal;
  double total = 0;
  for (std::size_t s = 0; s < traj.steps.size(); ++s) {
    const Waypoint& w = traj.steps[s];
    const double t = step_duration(arm, prev, w.goal);
    total += t;
    out.push_back(fmt::format("# step {}/{}: {} ({:.3f} s nominal); then READ addr {} len {} from each servo until it arrives",
                              s + 1, traj.steps.size(), step_name(traj, w), t, kPollAddress, kPollLength));
    packet(encode_sync_write(kPollAddress, 4, goal_entries(arm, w.goal, step_speeds(arm, prev, w.goal))));
    prev = w.goal;
  }
  out.push_back(fmt::format("# {} moves, {} steps, {:.2f} s of motion at the configured speeds (from home)", traj.moves,
                            traj.steps.size(), total));
  return out;
}

}  // namespace jig::arm
