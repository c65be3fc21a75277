#include <gtest/gtest.h>

#include <set>

#include "jig/arm/control_table.hpp"
#include "jig/arm/parser.hpp"
#include "jig/arm/protocol.hpp"

using namespace jig::arm;

namespace {
void expect_bytes(const Bytes& got, const Bytes& want) {
  ASSERT_EQ(got.size(), want.size()) << hex(got);
  for (std::size_t i = 0; i < want.size(); ++i)
    EXPECT_EQ(got[i], want[i]) << "byte " << i << " of " << hex(got) << ", expected " << hex(want);
}
}  // namespace

// e-Manual protocol 1.0 worked example: WRITE to id 1, address 0x0C, bytes 0x64 0xAA.
TEST(Protocol, ManualWriteExampleEveryByte) {
  const std::uint8_t data[] = {0x64, 0xAA};
  expect_bytes(encode_write(1, 0x0C, data), {0xFF, 0xFF, 0x01, 0x05, 0x03, 0x0C, 0x64, 0xAA, 0xDC});
  const std::uint8_t body[] = {0x01, 0x05, 0x03, 0x0C, 0x64, 0xAA};
  EXPECT_EQ(checksum(body), 0xDC);
}

TEST(Protocol, ManualExamplesOfEveryInstruction) {
  expect_bytes(encode_ping(1), {0xFF, 0xFF, 0x01, 0x02, 0x01, 0xFB});
  expect_bytes(encode_read(1, 0x2B, 1), {0xFF, 0xFF, 0x01, 0x04, 0x02, 0x2B, 0x01, 0xCC});  // read temperature
  const std::uint8_t goal500[] = {0xF4, 0x01};
  expect_bytes(encode_reg_write(1, 0x1E, goal500), {0xFF, 0xFF, 0x01, 0x05, 0x04, 0x1E, 0xF4, 0x01, 0xE2});
  expect_bytes(encode_action(), {0xFF, 0xFF, 0xFE, 0x02, 0x05, 0xFA});
  expect_bytes(encode_reset(0), {0xFF, 0xFF, 0x00, 0x02, 0x06, 0xF7});
  // SYNC_WRITE example: goal position and speed of ids 0..3.
  const SyncEntry e[] = {{0, {0x10, 0x00, 0x50, 0x01}},
                         {1, {0x20, 0x02, 0x60, 0x03}},
                         {2, {0x30, 0x00, 0x70, 0x01}},
                         {3, {0x20, 0x02, 0x80, 0x03}}};
  expect_bytes(encode_sync_write(0x1E, 4, e),
               {0xFF, 0xFF, 0xFE, 0x18, 0x83, 0x1E, 0x04, 0x00, 0x10, 0x00, 0x50, 0x01, 0x01, 0x20, 0x02, 0x60,
                0x03, 0x02, 0x30, 0x00, 0x70, 0x01, 0x03, 0x20, 0x02, 0x80, 0x03, 0x12});
  // Status packets: reply to PING, and to the temperature READ (32 C).
  const std::uint8_t temp[] = {0x20};
  expect_bytes(encode_status(1, 0, {}), {0xFF, 0xFF, 0x01, 0x02, 0x00, 0xFC});
  expect_bytes(encode_status(1, 0, temp), {0xFF, 0xFF, 0x01, 0x03, 0x00, 0x20, 0xDB});
}

TEST(Protocol, DecodeStatusWithEveryErrorBit) {
  const char* want[7] = {"input voltage", "angle limit", "overheating", "range", "checksum", "overload", "instruction"};
  std::set<std::string> names;
  for (int b = 0; b < 7; ++b) {
    const auto bit = static_cast<std::uint8_t>(1 << b);
    const Bytes pkt = encode_status(3, bit, {});
    const auto p = decode_exact(pkt, StreamKind::status);
    ASSERT_TRUE(p) << hex(pkt);
    EXPECT_EQ(p->id, 3);
    EXPECT_EQ(p->code, bit);
    const auto n = error_names(p->code);
    ASSERT_EQ(n.size(), 1u);
    EXPECT_EQ(n[0], want[b]);
    EXPECT_EQ(error_bit_name(bit), std::string(want[b]));
    names.insert(n[0]);
  }
  EXPECT_EQ(names.size(), 7u);
  EXPECT_EQ(describe_error(kOverload | kOverheating), "overheating, overload");
  EXPECT_EQ(describe_error(0), "none");
  EXPECT_EQ(error_names(kAllErrorBits).size(), 7u);
  // Bit 7 is never set in a status packet: the status parser refuses it.
  EXPECT_FALSE(decode_exact(encode_status(3, 0x80, {}), StreamKind::status));
}

TEST(Protocol, DescribeInstruction) {
  const std::uint8_t data[] = {0x64, 0xAA};
  auto p = decode_exact(encode_write(1, 0x0C, data), StreamKind::instruction);
  ASSERT_TRUE(p);
  EXPECT_EQ(describe_instruction(*p), "WRITE id 1 addr 12 [64 AA]");
  p = decode_exact(encode_read(7, 36, 2), StreamKind::instruction);
  EXPECT_EQ(describe_instruction(*p), "READ id 7 addr 36 len 2");
}

TEST(ControlTable, AddressesSizesAndRanges) {
  int next = 0;
  for (const auto& e : ax12a_control_table()) {
    EXPECT_GE(e.address, next) << e.name << " overlaps the previous entry";
    EXPECT_TRUE(e.size == 1 || e.size == 2) << e.name;
    EXPECT_LE(e.address + e.size, kControlTableSize) << e.name;
    EXPECT_LE(e.min, e.max) << e.name;
    EXPECT_EQ(e.eeprom, e.address < 24) << e.name << ": EEPROM is 0..23, RAM 24..49";
    next = e.address + e.size;
  }
  EXPECT_EQ(control_entry("Goal Position").address, reg::goal_position);
  EXPECT_EQ(control_entry("Moving Speed").address, reg::moving_speed);
  EXPECT_EQ(control_entry("Present Position").address, reg::present_position);
  EXPECT_EQ(control_entry("Moving").address, reg::moving);
  EXPECT_EQ(control_entry("Torque Enable").address, reg::torque_enable);
  EXPECT_EQ(control_entry("Status Return Level").address, reg::status_return_level);
  EXPECT_EQ(control_entry("Return Delay Time").address, reg::return_delay);
  EXPECT_EQ(control_entry("Return Delay Time").initial, 250);
  EXPECT_EQ(control_entry("Model Number").initial, kAx12aModelNumber);
  EXPECT_EQ(control_entry("Present Position").access, Access::read);
  EXPECT_FALSE(control_entry_at(10));  // reserved
}
