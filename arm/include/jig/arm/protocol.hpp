#pragma once
// Dynamixel Protocol 1.0 packets for the AX-12A (ROBOTIS e-Manual, "Protocol 1.0").
// Instruction packet: FF FF ID LEN INST P1..PN CHK, with LEN = N + 2.
// Status packet:      FF FF ID LEN ERR  P1..PN CHK.
// CHK = ~(ID + LEN + INST/ERR + P1 + ... + PN) & 0xFF.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace jig::arm {

using Bytes = std::vector<std::uint8_t>;

constexpr std::uint8_t kHeader = 0xFF;
constexpr std::uint8_t kBroadcastId = 0xFE;  // every servo obeys, none replies
constexpr std::uint8_t kMaxId = 0xFD;        // 0..253 are servo ids
// Longest packet we accept or send (DynamixelSDK protocol 1.0: 250 bytes);
// a LEN byte above kMaxLength is impossible and rejected by the parser.
constexpr std::size_t kMaxPacketSize = 250;
constexpr std::uint8_t kMaxLength = static_cast<std::uint8_t>(kMaxPacketSize - 4);
constexpr std::uint8_t kMinLength = 2;  // no parameters

enum class Instruction : std::uint8_t {
  ping = 0x01,
  read = 0x02,
  write = 0x03,
  reg_write = 0x04,
  action = 0x05,
  reset = 0x06,
  sync_write = 0x83,
};
const char* to_string(Instruction inst);
bool is_instruction(std::uint8_t code);  // one of the seven above

// The 7 error bits of a status packet (bit 7 is unused and always 0).
enum ErrorBit : std::uint8_t {
  kInputVoltage = 1 << 0,
  kAngleLimit = 1 << 1,
  kOverheating = 1 << 2,
  kRange = 1 << 3,
  kChecksum = 1 << 4,
  kOverload = 1 << 5,
  kInstruction = 1 << 6,
};
constexpr std::uint8_t kAllErrorBits = 0x7F;
// Name of one bit ("input voltage", "angle limit", "overheating", "range",
// "checksum", "overload", "instruction"); "" for a non-bit.
const char* error_bit_name(std::uint8_t bit);
std::vector<std::string> error_names(std::uint8_t error);  // every set bit, low to high
std::string describe_error(std::uint8_t error);             // "overload, overheating" or "none"

// ~(sum of bytes) & 0xFF over ID, LEN, INST/ERR and parameters.
std::uint8_t checksum(std::span<const std::uint8_t> id_to_last_param);

// A decoded packet (instruction or status: the framing is the same).
struct Packet {
  std::uint8_t id = 0;
  std::uint8_t code = 0;  // instruction code, or error bits in a status packet
  Bytes params;
  friend bool operator==(const Packet&, const Packet&) = default;
};

// Frames id, code and params. Precondition: params.size() <= kMaxLength - 2.
Bytes encode(std::uint8_t id, std::uint8_t code, std::span<const std::uint8_t> params);
inline Bytes encode(const Packet& p) { return encode(p.id, p.code, p.params); }

Bytes encode_ping(std::uint8_t id);
Bytes encode_read(std::uint8_t id, std::uint8_t address, std::uint8_t length);
Bytes encode_write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data);
Bytes encode_reg_write(std::uint8_t id, std::uint8_t address, std::span<const std::uint8_t> data);
Bytes encode_action(std::uint8_t id = kBroadcastId);
Bytes encode_reset(std::uint8_t id);
// One entry per servo: its id and exactly `length` data bytes.
struct SyncEntry {
  std::uint8_t id = 0;
  Bytes data;
};
// SYNC_WRITE to broadcast: params = address, length, then (id, data...) per servo.
// Precondition: each entry has `length` bytes; the packet fits kMaxPacketSize.
Bytes encode_sync_write(std::uint8_t address, std::uint8_t length, std::span<const SyncEntry> entries);
Bytes encode_status(std::uint8_t id, std::uint8_t error, std::span<const std::uint8_t> params);

// Little-endian 16-bit words, as the control table stores them.
inline std::uint8_t lo(int v) { return static_cast<std::uint8_t>(v & 0xFF); }
inline std::uint8_t hi(int v) { return static_cast<std::uint8_t>((v >> 8) & 0xFF); }
inline int word(std::uint8_t low, std::uint8_t high) { return low | (high << 8); }

std::string hex(std::span<const std::uint8_t> bytes);  // "FF FF 01 ..."
// One-line description of an instruction packet: "WRITE id 1 addr 12 [64 AA]".
std::string describe_instruction(const Packet& p);

}  // namespace jig::arm
