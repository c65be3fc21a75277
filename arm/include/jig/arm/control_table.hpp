#pragma once
// The AX-12A control table as data, in one place (ROBOTIS e-Manual, AX-12/AX-12A):
// address, size, access, EEPROM or RAM, factory default and valid range.
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace jig::arm {

enum class Access { read, read_write };

struct ControlEntry {
  std::string_view name;
  std::uint8_t address;
  std::uint8_t size;   // 1 or 2 bytes, little endian
  Access access;
  bool eeprom;         // kept across power cycles; writes refused while Lock = 1
  int initial;         // factory default (or the value at power-up for RAM)
  int min, max;        // valid range for writes
};

// Every entry, ascending by address. Bytes not covered (10, 19..23, 45) are reserved.
std::span<const ControlEntry> ax12a_control_table();
// The entry starting at `address`, or nullopt.
std::optional<ControlEntry> control_entry_at(std::uint8_t address);
// The entry named `name` (e.g. "Goal Position"); precondition: the name exists.
const ControlEntry& control_entry(std::string_view name);

constexpr std::uint8_t kControlTableSize = 50;   // addresses 0..49
constexpr int kAx12aModelNumber = 12;
constexpr double kDegPerUnit = 300.0 / 1023.0;   // position unit [deg]
constexpr double kRpmPerSpeedUnit = 0.111;       // moving speed unit [rpm]
constexpr double kMaxRpm = 114.0;                // no-load speed at 12 V; speed 0 = this

// Addresses used by the bus and the simulator (values checked against the table in tests).
namespace reg {
constexpr std::uint8_t model_number = 0;
constexpr std::uint8_t firmware = 2;
constexpr std::uint8_t id = 3;
constexpr std::uint8_t baud_rate = 4;
constexpr std::uint8_t return_delay = 5;
constexpr std::uint8_t cw_angle_limit = 6;
constexpr std::uint8_t ccw_angle_limit = 8;
constexpr std::uint8_t temperature_limit = 11;
constexpr std::uint8_t min_voltage = 12;
constexpr std::uint8_t max_voltage = 13;
constexpr std::uint8_t max_torque = 14;
constexpr std::uint8_t status_return_level = 16;
constexpr std::uint8_t alarm_led = 17;
constexpr std::uint8_t shutdown = 18;
constexpr std::uint8_t torque_enable = 24;
constexpr std::uint8_t led = 25;
constexpr std::uint8_t goal_position = 30;
constexpr std::uint8_t moving_speed = 32;
constexpr std::uint8_t torque_limit = 34;
constexpr std::uint8_t present_position = 36;
constexpr std::uint8_t present_speed = 38;
constexpr std::uint8_t present_load = 40;
constexpr std::uint8_t present_voltage = 42;
constexpr std::uint8_t present_temperature = 43;
constexpr std::uint8_t registered = 44;
constexpr std::uint8_t moving = 46;
constexpr std::uint8_t lock = 47;
constexpr std::uint8_t punch = 48;
}  // namespace reg

}  // namespace jig::arm
