#include "jig/arm/protocol.hpp"

#include <fmt/core.h>

#include "jig/core/assert.hpp"

namespace jig::arm {

const char* to_string(Instruction inst) {
  switch (inst) {
    case Instruction::ping: return "PING";
    case Instruction::read: return "READ";
    case Instruction::write: return "WRITE";
    case Instruction::reg_write: return "REG_WRITE";
    case Instruction::action: return "ACTION";
    case Instruction::reset: return "RESET";
    case Instruction::sync_write: return "SYNC_WRITE";
  }
  return "?";
}

bool is_instruction(std::uint8_t code) {
  switch (code) {
    case 0x01: case 0x02: case 0x03: case 0x04: case 0x05: case 0x06: case 0x83: return true;
    default: return false;
  }
}

const char* error_bit_name(std::uint8_t bit) {
  switch (bit) {
    case kInputVoltage: return "input voltage";
    case kAngleLimit: return "angle limit";
    case kOverheating: return "overheating";
    case kRange: return "range";
    case kChecksum: return "checksum";
    case kOverload: return "overload";
    case kInstruction: return "instruction";
    default: return "";
  }
}

std::vector<std::string> error_names(std::uint8_t error) {
  std::vector<std::string> out;
  for (int b = 0; b < 7; ++b) {
    const auto bit = static_cast<std::uint8_t>(1u << b);
    if (error & bit) out.emplace_back(error_bit_name(bit));
  }
  if (error & 0x80) out.emplace_back("bit 7 (undefined)");
  return out;
}

std::string describe_error(std::uint8_t error) {
  const auto names = error_names(error);
  if (names.empty()) return "none";
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::uint8_t checksum(std::span<const std::uint8_t> bytes) {
  unsigned sum = 0;
  for (auto b : bytes) sum += b;
  return static_cast<std::uint8_t>(~sum & 0xFF);
}

Bytes encode(std::uint8_t id, std::uint8_t code, std::span<const std::uint8_t> params) {
  JIG_ASSERT(params.size() + 2 <= kMaxLength, "encode: too many parameters for one packet");
  Bytes out;
  out.reserve(params.size() + 6);
  out.push_back(kHeader);
  out.push_back(kHeader);
  out.push_back(id);
  out.push_back(static_cast<std::uint8_t>(params.size() + 2));
  out.push_back(code);
  out.insert(out.end(), params.begin(), params.end());
  out.push_back(checksum(std::span(out).subspan(2)));
  return out;
}

static std::uint8_t code(Instruction i) { return static_cast<std::uint8_t>(i); }

Bytes encode_ping(std::uint8_t id) { return encode(id, code(Instruction::ping), {}); }

Bytes encode_read(std::uint8_t id, std::uint8_t address, std::uint8_t length) {
  const std::uint8_t p[] = {address, length};
  return encode(id, code(Instruction::read), p);
}

static Bytes addr_data(std::uint8_t address, std::span<const std::uint8_t> data) {
  Bytes p;
  p.reserve(data.size() + 1);
  p.push_back(address);
  p.insert(p.end(), data.begin(), data.end());
  return p;
}

Bytes encode_write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) {
  return encode(id, code(Instruction::write), addr_data(address, data));
}

Bytes encode_reg_write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data) {
  return encode(id, code(Instruction::reg_write), addr_data(address, data));
}

Bytes encode_action(std::uint8_t id) { return encode(id, code(Instruction::action), {}); }
Bytes encode_reset(std::uint8_t id) { return encode(id, code(Instruction::reset), {}); }

Bytes encode_sync_write(std::uint8_t address, std::uint8_t length, std::span<const SyncEntry> entries) {
  Bytes p;
  p.reserve(2 + entries.size() * (length + 1u));
  p.push_back(address);
  p.push_back(length);
  for (const auto& e : entries) {
    JIG_ASSERT(e.data.size() == length, "encode_sync_write: an entry's data is not `length` bytes");
    p.push_back(e.id);
    p.insert(p.end(), e.data.begin(), e.data.end());
  }
  return encode(kBroadcastId, code(Instruction::sync_write), p);
}

Bytes encode_status(std::uint8_t id, std::uint8_t error, std::span<const std::uint8_t> params) {
  return encode(id, error, params);
}

std::string hex(std::span<const std::uint8_t> bytes) {
  std::string s;
  s.reserve(bytes.size() * 3);
  for (auto b : bytes) {
    if (!s.empty()) s += ' ';
    s += fmt::format("{:02X}", b);
  }
  return s;
}

std::string describe_instruction(const Packet& p) {
  const std::string name = is_instruction(p.code) ? to_string(static_cast<Instruction>(p.code))
                                                   : fmt::format("0x{:02X}", p.code);
  const std::string id = p.id == kBroadcastId ? "broadcast" : fmt::format("id {}", p.id);
  switch (static_cast<Instruction>(p.code)) {
    case Instruction::read:
      if (p.params.size() == 2) return fmt::format("{} {} addr {} len {}", name, id, p.params[0], p.params[1]);
      break;
    case Instruction::write:
    case Instruction::reg_write:
      if (!p.params.empty())
        return fmt::format("{} {} addr {} [{}]", name, id, p.params[0], hex(std::span(p.params).subspan(1)));
      break;
    case Instruction::sync_write:
      if (p.params.size() >= 2 && p.params[1] > 0) {
        const std::size_t n = p.params[1] + 1u;
        std::string s = fmt::format("{} addr {} len {}", name, p.params[0], p.params[1]);
        for (std::size_t i = 2; i + n <= p.params.size(); i += n)
          s += fmt::format(" | id {} [{}]", p.params[i], hex(std::span(p.params).subspan(i + 1, n - 1)));
        return s;
      }
      break;
    default: break;
  }
  return fmt::format("{} {}{}{}", name, id, p.params.empty() ? "" : " ", hex(p.params));
}

}  // namespace jig::arm
