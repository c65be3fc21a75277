#include "jig/arm/control_table.hpp"

#include <array>

#include "jig/core/assert.hpp"

namespace jig::arm {

namespace {
using A = Access;
// AX-12A control table (e-Manual "AX-12/AX-12A", section 2. Control Table).
constexpr std::array<ControlEntry, 32> kTable{{
    {"Model Number", 0, 2, A::read, true, 12, 0, 65535},
    {"Firmware Version", 2, 1, A::read, true, 24, 0, 255},
    {"ID", 3, 1, A::read_write, true, 1, 0, 253},
    {"Baud Rate", 4, 1, A::read_write, true, 1, 0, 254},
    {"Return Delay Time", 5, 1, A::read_write, true, 250, 0, 254},
    {"CW Angle Limit", 6, 2, A::read_write, true, 0, 0, 1023},
    {"CCW Angle Limit", 8, 2, A::read_write, true, 1023, 0, 1023},
    {"Temperature Limit", 11, 1, A::read_write, true, 70, 0, 99},
    {"Min Voltage Limit", 12, 1, A::read_write, true, 60, 50, 250},
    {"Max Voltage Limit", 13, 1, A::read_write, true, 140, 50, 250},
    {"Max Torque", 14, 2, A::read_write, true, 1023, 0, 1023},
    {"Status Return Level", 16, 1, A::read_write, true, 2, 0, 2},
    {"Alarm LED", 17, 1, A::read_write, true, 36, 0, 127},
    {"Shutdown", 18, 1, A::read_write, true, 36, 0, 127},
    {"Torque Enable", 24, 1, A::read_write, false, 0, 0, 1},
    {"LED", 25, 1, A::read_write, false, 0, 0, 1},
    {"CW Compliance Margin", 26, 1, A::read_write, false, 1, 0, 255},
    {"CCW Compliance Margin", 27, 1, A::read_write, false, 1, 0, 255},
    {"CW Compliance Slope", 28, 1, A::read_write, false, 32, 0, 254},
    {"CCW Compliance Slope", 29, 1, A::read_write, false, 32, 0, 254},
    {"Goal Position", 30, 2, A::read_write, false, 512, 0, 1023},
    {"Moving Speed", 32, 2, A::read_write, false, 0, 0, 2047},
    {"Torque Limit", 34, 2, A::read_write, false, 1023, 0, 1023},
    {"Present Position", 36, 2, A::read, false, 512, 0, 1023},
    {"Present Speed", 38, 2, A::read, false, 0, 0, 2047},
    {"Present Load", 40, 2, A::read, false, 0, 0, 2047},
    {"Present Voltage", 42, 1, A::read, false, 120, 0, 255},
    {"Present Temperature", 43, 1, A::read, false, 32, 0, 255},
    {"Registered", 44, 1, A::read, false, 0, 0, 1},
    {"Moving", 46, 1, A::read, false, 0, 0, 1},
    {"Lock", 47, 1, A::read_write, false, 0, 0, 1},
    {"Punch", 48, 2, A::read_write, false, 32, 32, 1023},
}};
}  // namespace

std::span<const ControlEntry> ax12a_control_table() { return kTable; }

std::optional<ControlEntry> control_entry_at(std::uint8_t address) {
  for (const auto& e : ax12a_control_table())
    if (e.address == address) return e;
  return std::nullopt;
}

const ControlEntry& control_entry(std::string_view name) {
  for (const auto& e : ax12a_control_table())
    if (e.name == name) return e;
  JIG_ASSERT(false, "unknown control table entry");
  return kTable.front();
}

}  // namespace jig::arm
