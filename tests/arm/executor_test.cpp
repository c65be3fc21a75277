#include <gtest/gtest.h>

#include <fstream>

#include "jig/arm/control_table.hpp"
#include "jig/arm/error.hpp"
#include "jig/arm/executor.hpp"
#include "jig/arm/sim.hpp"
#include "test_util.hpp"

using namespace jig::arm;

namespace {
constexpr double kFastTime = 50;  // simulated motion 50x faster than real time

Trajectory fixture_trajectory(const ArmConfig& arm) {
  auto r = plan_trajectory(jig::read_plan(test::fixture_plan()), arm);
  EXPECT_TRUE(r.trajectory) << r.error;
  return *r.trajectory;
}

// The simulator, kFastTime times faster than real time, with these faults.
SimOptions fast_sim(std::vector<SimFault> faults = {}) {
  SimOptions o;
  o.time_scale = kFastTime;
  o.faults = std::move(faults);
  return o;
}

// Every goal the simulated servos received must lie within the arm's limits.
struct GoalAudit {
  const ArmConfig* arm;
  long goals = 0, outside = 0;
  void operator()(const std::string& line) {
    const auto j = nlohmann::json::parse(line);
    if (!j.contains("rx") || !j["checksum_ok"].get<bool>()) return;
    Bytes b;
    const std::string h = j["rx"];
    for (std::size_t i = 0; i + 1 < h.size(); i += 3) b.push_back(static_cast<std::uint8_t>(std::stoi(h.substr(i, 2), nullptr, 16)));
    const auto p = decode_exact(b, StreamKind::instruction);
    ASSERT_TRUE(p);
    const auto ids = arm->servo_ids();
    auto check = [&](std::uint8_t id, int goal) {
      ++goals;
      for (int i = 0; i < kServos; ++i)
        if (ids[i] == id) {
          const auto [lo_lim, hi_lim] = position_limits(*arm, i);
          if (goal < lo_lim || goal > hi_lim) ++outside;
        }
    };
    if (p->code == static_cast<std::uint8_t>(Instruction::sync_write) && p->params[0] == reg::goal_position) {
      const std::size_t n = p->params[1] + 1u;
      for (std::size_t i = 2; i + n <= p->params.size(); i += n) check(p->params[i], word(p->params[i + 1], p->params[i + 2]));
    }
    if (p->code == static_cast<std::uint8_t>(Instruction::write) && p->params[0] == reg::goal_position)
      check(p->id, word(p->params[1], p->params[2]));
  }
};

std::vector<nlohmann::json> read_log(const std::filesystem::path& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

// A transport that fails after `writes_left` writes: from then on the port is
// lost (lose_port), or only that next write throws DeviceError, a driver giving up (throw_once).
enum class Failure { lose_port, throw_once };
class FailingTransport final : public Transport {
 public:
  FailingTransport(Transport& inner, int writes_left, Failure failure = Failure::lose_port)
      : inner_(inner), left_(writes_left), failure_(failure) {}
  IoResult write(std::span<const std::uint8_t> b) override {
    const int left = left_--;
    if (failure_ == Failure::lose_port && left <= 0) return {IoStatus::closed, 0, "Input/output error"};
    if (failure_ == Failure::throw_once && left == 0) throw DeviceError("write failed");
    return inner_.write(b);
  }
  IoResult read_some(std::span<std::uint8_t> b, std::chrono::microseconds t) override {
    if (failure_ == Failure::lose_port && left_ <= 0) return {IoStatus::closed, 0, "Input/output error"};
    return inner_.read_some(b, t);
  }
  void discard_input() override { inner_.discard_input(); }

 private:
  Transport& inner_;
  int left_;
  Failure failure_;
};
// A transport that loses every `every`-th SYNC_WRITE on the wire (it never reaches the servos).
class LossyBroadcastTransport final : public Transport {
 public:
  LossyBroadcastTransport(Transport& inner, int every) : inner_(inner), every_(every) {}
  IoResult write(std::span<const std::uint8_t> b) override {
    if (b.size() > 4 && b[2] == kBroadcastId && b[4] == static_cast<std::uint8_t>(Instruction::sync_write) &&
        ++syncs_ % every_ == 0) {
      ++lost;
      return {IoStatus::ok, b.size(), {}};
    }
    return inner_.write(b);
  }
  IoResult read_some(std::span<std::uint8_t> b, std::chrono::microseconds t) override { return inner_.read_some(b, t); }
  void discard_input() override { inner_.discard_input(); }
  int lost = 0;

 private:
  Transport& inner_;
  int every_, syncs_ = 0;
};
}  // namespace

// The executor's bus log sink lives only while execute() runs: afterwards the
// bus logs to the sink it had before, never into the (finished) execution log.
TEST(Executor, RestoresTheBusLogSinkOnReturn) {
  const ArmConfig arm = test::fast_arm();
  const Trajectory traj = fixture_trajectory(arm);
  SimTransport t(fast_sim({{1, kOverload, 2}}));
  Bus bus(t, bus_options(arm));
  int before = 0;
  bus.log = [&](const nlohmann::json&) { ++before; };
  {
    ExecLog log(test::tmp("exec-sink.jsonl"));
    const auto rep = execute(traj, arm, bus, &log);
    EXPECT_EQ(rep.status, ExecStatus::stopped);
    EXPECT_EQ(before, 0) << "while it runs, the bus logs into the execution log only";
    const std::size_t lines = log.lines();
    EXPECT_GT(lines, 0u);
    ASSERT_TRUE(bus.ping(1).ok());
    EXPECT_EQ(log.lines(), lines) << "a transaction after execute() is not in its log";
  }
  EXPECT_EQ(before, 2) << "the PING's cmd and reply go to the previous sink";
}

TEST(Executor, RestoresTheBusLogSinkWhenItThrows) {
  const ArmConfig arm = test::fast_arm();
  const Trajectory traj = fixture_trajectory(arm);
  SimTransport sim(fast_sim());
  FailingTransport t(sim, 2, Failure::throw_once);
  Bus bus(t, bus_options(arm));
  int before = 0;
  bus.log = [&](const nlohmann::json&) { ++before; };
  {
    ExecLog log(test::tmp("exec-throw.jsonl"));
    EXPECT_EQ(jig::test::error_of<DeviceError>([&] { (void)execute(traj, arm, bus, &log); }), "write failed");
    EXPECT_EQ(before, 0);
  }
  // The execution log is gone: a sink still writing into it would be a use after free.
  ASSERT_TRUE(bus.ping(1).ok());
  EXPECT_EQ(before, 2);
}

TEST(Executor, LostBroadcastGoalsAreSeenInThePollAndSentAgain) {
  const ArmConfig arm = test::fast_arm();
  const Trajectory traj = fixture_trajectory(arm);
  SimTransport sim(fast_sim());
  LossyBroadcastTransport t(sim, 5);
  Bus bus(t, bus_options(arm));
  const auto rep = execute(traj, arm, bus, nullptr);
  ASSERT_EQ(rep.status, ExecStatus::done) << rep.reason;
  EXPECT_GT(t.lost, 3);
  EXPECT_EQ(rep.goal_resends, t.lost);
  for (int i = 0; i < kServos; ++i)
    EXPECT_NEAR(sim.bus().servo(arm.servo_ids()[i])->position(), traj.steps.back().goal[i], arm.motion.arrive_tolerance);
}

TEST(Executor, FixturePlanEndsWithEveryServoAtItsFinalTarget) {
  const ArmConfig arm = test::fast_arm();
  const Trajectory traj = fixture_trajectory(arm);
  SimTransport t(fast_sim());
  GoalAudit audit{&arm};
  t.bus().log = std::ref(audit);
  Bus bus(t, bus_options(arm));
  const auto log_path = test::tmp("exec-fixture.jsonl");
  ExecReport rep;
  {
    ExecLog log(log_path);
    rep = execute(traj, arm, bus, &log);
  }
  ASSERT_EQ(rep.status, ExecStatus::done) << rep.reason;
  EXPECT_EQ(rep.steps_done, static_cast<int>(traj.steps.size()));
  EXPECT_GT(rep.nominal_motion_s, 1.0);
  const auto ids = arm.servo_ids();
  for (int i = 0; i < kServos; ++i) {
    const ServoSim* s = t.bus().servo(ids[i]);
    EXPECT_EQ(s->goal(), traj.steps.back().goal[i]) << "servo " << int(ids[i]);
    EXPECT_NEAR(s->position(), traj.steps.back().goal[i], arm.motion.arrive_tolerance) << "servo " << int(ids[i]);
    EXPECT_FALSE(s->moving());
  }
  EXPECT_EQ(audit.outside, 0);
  EXPECT_EQ(audit.goals, rep.sync_writes * kServos);
  const auto log = read_log(log_path);
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.front()["type"], "start");
  EXPECT_EQ(log.back()["type"], "end");
  EXPECT_EQ(log.back()["status"], "done");
  long steps = 0, cmds = 0, replies = 0;
  for (const auto& j : log) {
    steps += j["type"] == "step";
    cmds += j["type"] == "cmd";
    replies += j["type"] == "reply";
  }
  EXPECT_EQ(steps, rep.steps_total);
  EXPECT_EQ(cmds, rep.bus.commands);
  EXPECT_EQ(replies, rep.bus.replies);
  EXPECT_EQ(cmds - replies, rep.sync_writes) << "every command but the broadcasts has its reply logged";
}

TEST(Executor, OverloadStopsWithTorqueOffNamingTheServo) {
  const ArmConfig arm = test::fast_arm();
  const Trajectory traj = fixture_trajectory(arm);
  SimTransport t(fast_sim({{3, kOverload, 6}}));
  Bus bus(t, bus_options(arm));
  const auto rep = execute(traj, arm, bus, nullptr);
  ASSERT_EQ(rep.status, ExecStatus::stopped);
  ASSERT_TRUE(rep.servo);
  EXPECT_EQ(*rep.servo, 3);
  EXPECT_EQ(rep.reason.rfind("servo 3: overload (move 1 ", 0), 0u) << rep.reason;
  EXPECT_LT(rep.steps_done, rep.steps_total);
  for (auto& s : t.bus().servos()) EXPECT_EQ(s.read(reg::torque_enable, 1), 0) << "servo " << int(s.id());
}

TEST(Executor, HoldModeKeepsTorqueAndFreezesGoals) {
  ArmConfig arm = test::fast_arm();
  arm.bus.on_stop = StopMode::hold;
  const Trajectory traj = fixture_trajectory(arm);
  SimTransport t(fast_sim({{5, kOverheating, 4}}));
  Bus bus(t, bus_options(arm));
  const auto rep = execute(traj, arm, bus, nullptr);
  ASSERT_EQ(rep.status, ExecStatus::stopped);
  EXPECT_EQ(*rep.servo, 5);
  EXPECT_NE(rep.reason.find("overheating"), std::string::npos) << rep.reason;
  for (int i = 0; i < kArmJoints; ++i) {
    const ServoSim* s = t.bus().servo(arm.servo_ids()[i]);
    EXPECT_EQ(s->read(reg::torque_enable, 1), 1);
    EXPECT_EQ(s->goal(), rep.last_present[i]);
  }
}

TEST(Executor, DropsAndCorruptionCompleteOrStopSafelyNeverOutsideLimits) {
  const ArmConfig arm = test::fast_arm();
  const Trajectory traj = fixture_trajectory(arm);
  int done = 0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SimOptions o = test::faulty_sim(0.05, 0.01, seed);
    o.time_scale = kFastTime;
    SimTransport t(o);
    GoalAudit audit{&arm};
    t.bus().log = std::ref(audit);
    Bus bus(t, bus_options(arm));
    const auto rep = execute(traj, arm, bus, nullptr);
    EXPECT_EQ(audit.outside, 0) << "seed " << seed;
    EXPECT_GT(rep.bus.retries, 0) << "seed " << seed << ": faults must have happened";
    if (rep.status == ExecStatus::done) {
      ++done;
      for (int i = 0; i < kServos; ++i)
        EXPECT_NEAR(t.bus().servo(arm.servo_ids()[i])->position(), traj.steps.back().goal[i], arm.motion.arrive_tolerance);
    } else {
      ASSERT_TRUE(rep.servo) << rep.reason;
      EXPECT_NE(rep.reason.find("servo"), std::string::npos) << rep.reason;
      for (auto& s : t.bus().servos()) EXPECT_EQ(s.read(reg::torque_enable, 1), 0);
    }
  }
  EXPECT_GE(done, 2) << "with 4 attempts per command nearly every run completes";
}

TEST(Executor, LostPortStopsWithACompleteLog) {
  const ArmConfig arm = test::fast_arm();
  const Trajectory traj = fixture_trajectory(arm);
  SimTransport sim(fast_sim());
  FailingTransport t(sim, 120);
  Bus bus(t, bus_options(arm));
  const auto log_path = test::tmp("exec-lost.jsonl");
  std::filesystem::remove(log_path);
  ExecReport rep;
  {
    ExecLog log(log_path);
    rep = execute(traj, arm, bus, &log);
    log.finish();
  }
  ASSERT_EQ(rep.status, ExecStatus::stopped);
  EXPECT_NE(rep.reason.find("port lost"), std::string::npos) << rep.reason;
  EXPECT_GT(rep.steps_done, 0);
  const auto log = read_log(log_path);
  ASSERT_GE(log.size(), 3u);
  EXPECT_EQ(log.back()["type"], "end");
  EXPECT_EQ(log.back()["status"], "stopped");
  EXPECT_EQ(log[log.size() - 2]["type"], "stop");
  EXPECT_EQ(log[log.size() - 3]["type"], "port_error");
  EXPECT_FALSE(std::filesystem::exists(log_path.string() + ".partial"));
}

TEST(Executor, StatusReturnLevel1IsDetectedAndHonoured) {
  const ArmConfig arm = test::fast_arm();
  const Trajectory traj = fixture_trajectory(arm);
  SimTransport t(fast_sim());
  Bus bus(t, bus_options(arm));
  for (auto id : arm.servo_ids()) {
    const std::uint8_t one[] = {1};
    ASSERT_TRUE(bus.write(id, reg::status_return_level, one).ok());
  }
  const auto rep = execute(traj, arm, bus, nullptr);
  ASSERT_EQ(rep.status, ExecStatus::done) << rep.reason;
  EXPECT_EQ(bus.options().status_return_level, 1);
  EXPECT_EQ(rep.bus.timeouts, 0) << "no waiting for WRITE replies that never come";
}

TEST(Executor, DryRunListsEveryPacket) {
  const ArmConfig arm = test::default_arm();
  const Trajectory traj = fixture_trajectory(arm);
  const auto lines = dry_run_lines(traj, arm);
  int syncs = 0;
  for (const auto& l : lines)
    if (l.rfind("FF FF FE", 0) == 0 && l.find("SYNC_WRITE addr 30 len 4") != std::string::npos) ++syncs;
  EXPECT_EQ(syncs, static_cast<int>(traj.steps.size()));
  EXPECT_EQ(lines[1].substr(0, 17), "FF FF 01 02 01 FB");  // PING id 1
}
