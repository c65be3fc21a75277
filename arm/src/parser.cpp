#include "jig/arm/parser.hpp"

namespace jig::arm {

void PacketParser::feed(std::span<const std::uint8_t> bytes) {
  compact();
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
}

void PacketParser::clear() {
  buf_.clear();
  pos_ = 0;
}

void PacketParser::compact() {
  if (pos_ == 0) return;
  buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
  pos_ = 0;
}

std::optional<Frame> PacketParser::next() {
  for (;;) {
    const std::size_t avail = buf_.size() - pos_;
    if (avail < 2) return std::nullopt;
    const std::uint8_t* p = buf_.data() + pos_;
    if (p[0] != kHeader || p[1] != kHeader) {
      ++stats_.garbage_bytes;
      ++pos_;
      continue;
    }
    if (avail < 4) return std::nullopt;
    const std::uint8_t id = p[2];
    const std::uint8_t len = p[3];
    // id 0xFF: FF FF FF..., the header may start one byte later.
    const bool bad_id = id == 0xFF || (kind_ == StreamKind::status && id > kMaxId);
    if (bad_id || len < kMinLength || len > kMaxLength) {
      ++stats_.bad_headers;
      ++pos_;
      continue;
    }
    const std::size_t total = std::size_t{len} + 4;
    if (avail < total) return std::nullopt;
    const std::uint8_t code = p[4];
    if (kind_ == StreamKind::status && (code & 0x80)) {
      ++stats_.bad_headers;
      ++pos_;
      continue;
    }
    Frame f;
    f.packet.id = id;
    f.packet.code = code;
    f.packet.params.assign(p + 5, p + total - 1);
    f.checksum_ok = checksum(std::span(p + 2, total - 3)) == p[total - 1];
    if (f.checksum_ok) {
      pos_ += total;
      ++stats_.packets;
    } else {
      pos_ += 2;
      ++stats_.bad_checksums;
    }
    return f;
  }
}

std::optional<Packet> PacketParser::next_good() {
  while (auto f = next()) {
    if (f->checksum_ok) return std::move(f->packet);
  }
  return std::nullopt;
}

std::optional<Packet> decode_exact(std::span<const std::uint8_t> bytes, StreamKind kind) {
  if (bytes.size() < 6 || bytes.size() > kMaxPacketSize) return std::nullopt;
  if (bytes[0] != kHeader || bytes[1] != kHeader) return std::nullopt;
  if (std::size_t{bytes[3]} + 4 != bytes.size()) return std::nullopt;
  PacketParser parser(kind);
  parser.feed(bytes);
  auto f = parser.next();
  if (!f || !f->checksum_ok || parser.buffered() != 0) return std::nullopt;
  return std::move(f->packet);
}

}  // namespace jig::arm
