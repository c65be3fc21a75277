#include <gtest/gtest.h>

#include <thread>

#include "jig/arm/bus.hpp"
#include "jig/arm/control_table.hpp"
#include "jig/arm/sim.hpp"
#include "jig/arm/error.hpp"
#include "test_util.hpp"

using namespace jig::arm;
using namespace std::chrono_literals;

namespace {
BusOptions fast() {
  BusOptions o;
  o.timeout = 2ms;
  o.retries = 3;
  return o;
}
}  // namespace

TEST(Bus, PingReadWriteOverInProcessSim) {
  SimTransport t(SimOptions{});
  Bus bus(t, fast());
  std::vector<nlohmann::json> log;
  bus.log = [&](const nlohmann::json& j) { log.push_back(j); };
  auto r = bus.ping(2);
  ASSERT_TRUE(r.ok()) << r.cause;
  EXPECT_EQ(r.attempts, 1);
  r = bus.read(2, reg::model_number, 2);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(word(r.data[0], r.data[1]), 12);
  const std::uint8_t goal[] = {lo(600), hi(600)};
  r = bus.write(2, reg::goal_position, goal);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.error, 0);
  EXPECT_EQ(t.bus().servo(2)->goal(), 600);
  ASSERT_EQ(log.size(), 6u);  // cmd + reply for each
  EXPECT_EQ(log[0]["type"], "cmd");
  EXPECT_EQ(log[0]["bytes"], "FF FF 02 02 01 FA");
  EXPECT_EQ(log[1]["type"], "reply");
  EXPECT_EQ(log[1]["bytes"], "FF FF 02 02 00 FB");
}

TEST(Bus, TimeoutIsAResultNamingServoAndCause) {
  SimOptions o;
  o.drop = 1.0;
  SimTransport t(o);
  Bus bus(t, fast());
  const auto r = bus.read(3, reg::present_position, 2);
  EXPECT_EQ(r.status, BusStatus::timeout);
  EXPECT_EQ(r.id, 3);
  EXPECT_EQ(r.attempts, 4);
  EXPECT_EQ(r.cause, "servo 3: no reply to READ id 3 addr 36 len 2 within 2 ms after 4 attempts");
  EXPECT_EQ(bus.stats().retries, 3);
  const auto absent = bus.ping(42);
  EXPECT_EQ(absent.status, BusStatus::timeout);
  EXPECT_NE(absent.cause.find("servo 42"), std::string::npos);
}

TEST(Bus, CorruptRepliesAreRetriedThenReported) {
  SimTransport t(test::faulty_sim(0.0, 1.0, 5));
  Bus bus(t, fast());
  const auto r = bus.ping(1);
  EXPECT_NE(r.status, BusStatus::ok);
  EXPECT_EQ(r.attempts, 4);
  EXPECT_NE(r.cause.find("servo 1"), std::string::npos) << r.cause;
}

TEST(Bus, RetriesRecoverFromDropsAndCorruption) {
  SimTransport t(test::faulty_sim(0.2, 0.1, 11));
  Bus bus(t, fast());
  int ok = 0;
  for (int i = 0; i < 500; ++i) ok += bus.read(1 + i % 5, reg::present_position, 2).ok();
  // Per attempt ~28% fail; 4 attempts: ~0.6% of transactions fail.
  EXPECT_GE(ok, 490);
  EXPECT_GT(bus.stats().retries, 100);
}

TEST(Bus, LostPortIsAPortError) {
  SimTransport t(SimOptions{});
  Bus bus(t, fast());
  t.closed = true;
  const auto r = bus.ping(1);
  EXPECT_EQ(r.status, BusStatus::port_error);
  EXPECT_EQ(r.attempts, 1) << "no retry on a lost port";
  EXPECT_NE(r.cause.find("port lost"), std::string::npos) << r.cause;
}

TEST(Bus, SerialPortAgainstPtySim) {
  SimOptions o;
  o.time_scale = 1;
  PtySim sim(o);
  std::atomic<bool> stop{false};
  std::thread server([&] { sim.serve(stop); });
  {
    auto port = open_serial(sim.path());
    BusOptions bo;
    bo.timeout = 50ms;
    Bus bus(*port, bo);
    for (std::uint8_t id = 1; id <= 5; ++id) {
      const auto r = bus.ping(id);
      EXPECT_TRUE(r.ok()) << r.cause;
      EXPECT_GT(r.round_trip.count(), 400) << "the reply comes after the 500 us return delay";
    }
    const auto r = bus.read(4, reg::model_number, 2);
    ASSERT_TRUE(r.ok()) << r.cause;
    EXPECT_EQ(word(r.data[0], r.data[1]), 12);
    const auto none = bus.ping(6);
    EXPECT_EQ(none.status, BusStatus::timeout);
    EXPECT_EQ(none.attempts, bo.retries + 1);
  }
  stop = true;
  server.join();
  EXPECT_GE(sim.bus().stats().packets, 7u);
}

TEST(Bus, OpenMissingPortThrowsDeviceErrorNamingIt) {
  const std::string e = jig::test::error_of<DeviceError>([] { open_serial("/dev/jig-no-such-port"); });
  EXPECT_NE(e.find("/dev/jig-no-such-port: cannot open serial port"), std::string::npos) << e;
}
