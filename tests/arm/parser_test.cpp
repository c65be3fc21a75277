#include <gtest/gtest.h>

#include <random>

#include "jig/arm/parser.hpp"

using namespace jig::arm;

namespace {
// Reference: parses a whole buffer by trying a packet at each position
// (plain loop, no incremental state). Stops at an incomplete plausible frame,
// as a stream parser must wait for its bytes.
std::vector<Frame> reference_parse(const Bytes& b, StreamKind kind) {
  std::vector<Frame> out;
  std::size_t i = 0;
  while (i + 1 < b.size()) {
    if (b[i] != 0xFF || b[i + 1] != 0xFF) { ++i; continue; }
    if (i + 4 > b.size()) break;
    const int id = b[i + 2], len = b[i + 3];
    if (id == 0xFF || (kind == StreamKind::status && id > 0xFD) || len < 2 || len > 246) { ++i; continue; }
    if (i + 4 + static_cast<std::size_t>(len) > b.size()) break;
    if (kind == StreamKind::status && (b[i + 4] & 0x80)) { ++i; continue; }
    unsigned sum = 0;
    for (int k = 2; k < 4 + len - 1; ++k) sum += b[i + static_cast<std::size_t>(k)];
    Frame f;
    f.packet.id = b[i + 2];
    f.packet.code = b[i + 4];
    f.packet.params.assign(b.begin() + static_cast<long>(i) + 5, b.begin() + static_cast<long>(i) + 3 + len);
    f.checksum_ok = static_cast<std::uint8_t>(~sum) == b[i + 3 + static_cast<std::size_t>(len)];
    out.push_back(f);
    i += f.checksum_ok ? 4 + static_cast<std::size_t>(len) : 1;
  }
  return out;
}

Packet random_status(std::mt19937& rng) {
  Packet p;
  p.id = static_cast<std::uint8_t>(rng() % 254);
  p.code = static_cast<std::uint8_t>(rng() % 128);
  p.params.resize(rng() % 20);
  for (auto& x : p.params) x = static_cast<std::uint8_t>(rng());
  return p;
}

std::vector<Frame> parse_in_chunks(const Bytes& stream, StreamKind kind, std::mt19937& rng) {
  PacketParser parser(kind);
  std::vector<Frame> out;
  std::size_t i = 0;
  while (i < stream.size()) {
    const std::size_t n = std::min<std::size_t>(1 + rng() % 16, stream.size() - i);
    parser.feed(std::span(stream).subspan(i, n));
    i += n;
    while (auto f = parser.next()) out.push_back(*f);
  }
  EXPECT_LE(parser.buffered(), stream.size());
  return out;
}
}  // namespace

TEST(Parser, OneByteAtATime) {
  const std::uint8_t data[] = {0x64, 0xAA};
  const Bytes pkt = encode_write(1, 0x0C, data);
  PacketParser parser(StreamKind::instruction);
  for (std::size_t i = 0; i + 1 < pkt.size(); ++i) {
    parser.feed(std::span(pkt).subspan(i, 1));
    EXPECT_FALSE(parser.next()) << "complete after " << i + 1 << " bytes";
  }
  parser.feed(std::span(pkt).subspan(pkt.size() - 1));
  auto f = parser.next();
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->checksum_ok);
  EXPECT_EQ(f->packet.id, 1);
  EXPECT_EQ(f->packet.code, 0x03);
  EXPECT_EQ(f->packet.params, (Bytes{0x0C, 0x64, 0xAA}));
  EXPECT_EQ(parser.buffered(), 0u);
}

TEST(Parser, RejectsImpossibleLengthsAndIdsThenResyncs) {
  const Bytes good = encode_status(2, 0, std::vector<std::uint8_t>{0x10});
  for (std::uint8_t bad_len : {0x00, 0x01, 0xF7, 0xFF}) {
    PacketParser parser(StreamKind::status);
    Bytes s{0xFF, 0xFF, 0x02, bad_len};
    s.insert(s.end(), good.begin(), good.end());
    parser.feed(s);
    auto p = parser.next_good();
    ASSERT_TRUE(p) << "length " << int(bad_len);
    EXPECT_EQ(p->params, Bytes{0x10});
    EXPECT_GE(parser.stats().bad_headers, 1u);
  }
  PacketParser parser(StreamKind::status);
  Bytes s{0xFF, 0xFF, 0xFF, 0xFF, 0xFE, 0x02, 0x00, 0xFF};  // FF FF FF, then a status "from" broadcast
  s.insert(s.end(), good.begin(), good.end());
  parser.feed(s);
  auto p = parser.next();
  ASSERT_TRUE(p);
  EXPECT_EQ(p->packet.id, 2);
  EXPECT_TRUE(p->checksum_ok);
}

TEST(Parser, BadChecksumIsReportedAndPacketInsideIsFound) {
  const Bytes good = encode_status(4, 0, std::vector<std::uint8_t>{1, 2, 3});
  Bytes s{0xFF, 0xFF, 0x01, 0x09, 0x00};  // claims 9 bytes: swallows the good packet's start
  s.insert(s.end(), good.begin(), good.end());
  s.insert(s.end(), 4, 0x00);
  PacketParser parser(StreamKind::status);
  parser.feed(s);
  auto f = parser.next();
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->checksum_ok);
  auto g = parser.next();
  ASSERT_TRUE(g);
  EXPECT_TRUE(g->checksum_ok);
  EXPECT_EQ(g->packet.id, 4);
  EXPECT_EQ(g->packet.params, (Bytes{1, 2, 3}));
}

// Garbage without 0xFF between packets: every packet comes out, in order, whatever the chunking.
TEST(Parser, ResyncOnRandomGarbageRecoversEveryPacket) {
  std::mt19937 rng(20261212);
  for (int stream = 0; stream < 3000; ++stream) {
    Bytes s;
    std::vector<Packet> sent;
    const int n = 1 + static_cast<int>(rng() % 8);
    for (int k = 0; k < n; ++k) {
      const int garbage = static_cast<int>(rng() % 30);
      for (int g = 0; g < garbage; ++g) s.push_back(static_cast<std::uint8_t>(rng() % 255));  // 0..254
      sent.push_back(random_status(rng));
      const Bytes pkt = encode(sent.back());
      s.insert(s.end(), pkt.begin(), pkt.end());
    }
    std::vector<Packet> got;
    for (auto& f : parse_in_chunks(s, StreamKind::status, rng))
      if (f.checksum_ok) got.push_back(f.packet);
    ASSERT_EQ(got.size(), sent.size()) << "stream " << stream << ": " << hex(s);
    for (std::size_t k = 0; k < sent.size(); ++k) EXPECT_EQ(got[k], sent[k]) << "stream " << stream;
  }
}

// Hostile garbage (0xFF runs, fake headers, damaged packets): the incremental
// parser agrees with the whole-buffer reference for every chunking, and damaged
// packets never come out intact.
TEST(Parser, ResyncMatchesReferenceOnHostileStreams) {
  std::mt19937 rng(7);
  std::size_t sent_total = 0, recovered = 0;
  for (int stream = 0; stream < 4000; ++stream) {
    Bytes s;
    std::vector<Packet> sent;
    std::vector<Packet> damaged;
    const int n = 1 + static_cast<int>(rng() % 6);
    for (int k = 0; k < n; ++k) {
      const int garbage = static_cast<int>(rng() % 12);
      for (int g = 0; g < garbage; ++g) {
        const unsigned r = rng() % 4;
        s.push_back(r == 0 ? 0xFF : static_cast<std::uint8_t>(rng()));
      }
      Packet p = random_status(rng);
      Bytes pkt = encode(p);
      if (rng() % 5 == 0) {  // damage one byte
        pkt[rng() % pkt.size()] ^= static_cast<std::uint8_t>(1 + rng() % 255);
        damaged.push_back(p);
      } else {
        sent.push_back(p);
      }
      s.insert(s.end(), pkt.begin(), pkt.end());
    }
    // Idle line after the burst: a fake header that claims a long frame is completed and rejected.
    s.insert(s.end(), kMaxPacketSize, 0x00);
    const auto ref = reference_parse(s, StreamKind::status);
    const auto got = parse_in_chunks(s, StreamKind::status, rng);
    std::vector<Packet> ref_good, got_good;
    for (auto& f : ref) if (f.checksum_ok) ref_good.push_back(f.packet);
    for (auto& f : got) if (f.checksum_ok) got_good.push_back(f.packet);
    ASSERT_EQ(got_good, ref_good) << "stream " << stream << ": " << hex(s);
    for (const auto& d : damaged)
      for (const auto& g : got_good)
        if (g == d) {
          // Same content can only come from a duplicate packet sent intact.
          EXPECT_NE(std::find(sent.begin(), sent.end(), d), sent.end()) << "damaged packet came out: " << hex(s);
        }
    sent_total += sent.size();
    std::size_t j = 0;
    for (const auto& g : got_good)
      if (j < sent.size() && g == sent[j]) ++j;
    recovered += j;
  }
  // Only a fake frame with a matching checksum (1 in 256) can swallow a real packet.
  const double ratio = static_cast<double>(recovered) / static_cast<double>(sent_total);
  std::cerr << "[ parser ] recovered " << recovered << " of " << sent_total << " intact packets in hostile streams\n";
  EXPECT_GT(ratio, 0.98);
}
