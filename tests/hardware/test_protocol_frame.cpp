// Framing: the layout of an encoded frame, the decoder fed byte by byte and in every chunk size,
// garbage between frames, corrupted lengths (never a stall), the resync one byte after the start
// marker on a bad CRC, a truncated frame, and 1 % random byte corruption over 10,000 frames.
#include <QTest>
#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "hardware/protocol/crc.h"
#include "hardware/protocol/frame.h"
#include "hardware/protocol/messages.h"

using namespace smc::protocol;

namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes frame_of(std::uint8_t type, const Bytes& payload) {
  Bytes out(kMaxFrameSize);
  out.resize(encode_frame(type, payload, out));
  return out;
}

Bytes heartbeat(std::uint32_t counter) {
  Heartbeat m;
  m.counter = counter;
  Bytes out(kMaxFrameSize);
  out.resize(encode_message(m, out));
  return out;
}

void append(Bytes& to, const Bytes& b) {
  to.insert(to.end(), b.begin(), b.end());
}

struct Got {
  std::uint8_t type;
  Bytes payload;
  bool operator==(const Got&) const = default;
};

// Feeds `stream` in chunks of `chunk` bytes and returns the frames in order.
std::vector<Got> decode_all(FrameDecoder& d, const Bytes& stream, std::size_t chunk) {
  std::vector<Got> got;
  for (std::size_t i = 0; i < stream.size(); i += chunk) {
    const std::size_t n = std::min(chunk, stream.size() - i);
    d.feed(std::span(stream).subspan(i, n), [&](const Frame& f) {
      got.push_back({f.type, Bytes(f.payload.begin(), f.payload.end())});
    });
  }
  return got;
}

// bytes = bytes of valid frames + bytes skipped + bytes still buffered.
bool counters_consistent(const FrameDecoder& d, const std::vector<Got>& got) {
  std::uint64_t frame_bytes = 0;
  for (const Got& g : got) frame_bytes += g.payload.size() + kFrameOverhead;
  const DecoderCounters& c = d.counters();
  return c.frames == got.size() && c.bytes == frame_bytes + c.bytes_skipped + d.buffered();
}

}  // namespace

class TestProtocolFrame : public QObject {
  Q_OBJECT
 private slots:
  void frameLayout() {
    // STOP (type 0x23, empty payload), as in docs/protocol.md example 2.
    const Bytes stop{0xA5, 0x5A, 0x23, 0x00, 0x00, 0xAB, 0xE8, 0xC8, 0xA2, 0xC6};
    QCOMPARE(frame_of(0x23, {}), stop);
    // HEARTBEAT counter = 1 through the untyped encoder.
    const Bytes hb{0xA5, 0x5A, 0x02, 0x04, 0x00, 0xD7, 0x01, 0x00, 0x00, 0x00, 0xC8, 0xF7, 0x52, 0x18};
    QCOMPARE(frame_of(0x02, {0x01, 0x00, 0x00, 0x00}), hb);
  }

  void sizeLimits() {
    Bytes out(kMaxFrameSize + 16);
    const Bytes max_payload(kMaxPayload, 0x5A);
    QCOMPARE(encode_frame(0x41, max_payload, out), std::size_t{1034});
    QCOMPARE(kMaxFrameSize, std::size_t{1034});
    QCOMPARE(out[3], std::uint8_t{0x00});  // 1024 = 0x0400, little-endian
    QCOMPARE(out[4], std::uint8_t{0x04});
    const Bytes too_big(kMaxPayload + 1, 0);
    QCOMPARE(encode_frame(0x41, too_big, out), std::size_t{0});
    Bytes small(13);
    QCOMPARE(encode_frame(0x02, Bytes{1, 2, 3, 4}, small), std::size_t{0});  // needs 14
    FrameDecoder d;
    const auto got = decode_all(d, Bytes(out.begin(), out.begin() + 1034), 1034);
    QCOMPARE(got.size(), std::size_t{1});
    QCOMPARE(got[0].payload, max_payload);
  }

  void everyChunkSizeGivesTheSameFrames() {
    Bytes stream{0x00, 0xA5, 0x13, 0x5A};  // garbage, including a lone start byte
    append(stream, heartbeat(1));
    append(stream, frame_of(0x41, Bytes(300, 0xA5)));  // a payload full of start bytes
    stream.push_back(0xA5);
    stream.push_back(0x5A);  // a start marker with nothing valid after it
    append(stream, heartbeat(2));
    append(stream, frame_of(0x23, {}));
    const std::vector<Got> expected{
        {0x02, {1, 0, 0, 0}}, {0x41, Bytes(300, 0xA5)}, {0x02, {2, 0, 0, 0}}, {0x23, {}}};
    FrameDecoder reference;
    const auto ref_got = decode_all(reference, stream, stream.size());
    QCOMPARE(ref_got, expected);
    for (std::size_t chunk = 1; chunk <= stream.size(); ++chunk) {
      FrameDecoder d;
      const auto got = decode_all(d, stream, chunk);
      QVERIFY2(got == expected, qPrintable(QString("chunk %1").arg(chunk)));
      QCOMPARE(d.counters().bytes_skipped, std::uint64_t{6});
      QCOMPARE(d.counters().resyncs, std::uint64_t{2});
      QVERIFY(counters_consistent(d, got));
    }
  }

  void garbageBetweenFrames() {
    std::mt19937 rng(7);
    Bytes stream;
    std::uint64_t garbage = 0;
    for (std::uint32_t i = 0; i < 200; ++i) {
      const std::size_t n = rng() % 40;
      for (std::size_t k = 0; k < n; ++k) {
        // Garbage rich in start markers and fake headers.
        const std::uint8_t b = rng() % 3 == 0   ? kSync0
                               : rng() % 3 == 0 ? kSync1
                                                : static_cast<std::uint8_t>(rng());
        stream.push_back(b);
      }
      garbage += n;
      append(stream, heartbeat(i));
    }
    FrameDecoder d;
    const auto got = decode_all(d, stream, 17);
    QCOMPARE(got.size(), std::size_t{200});
    for (std::uint32_t i = 0; i < 200; ++i) {
      Heartbeat hb;
      QCOMPARE(decode_message(Frame{got[i].type, got[i].payload}, hb), DecodeStatus::ok);
      QCOMPARE(hb.counter, i);
    }
    QCOMPARE(d.counters().bytes_skipped, garbage);
    QVERIFY(d.counters().resyncs > 100);
    QVERIFY(counters_consistent(d, got));
  }

  void corruptedLengthNeverStalls() {
    // Any corruption of either length byte is caught by the header check at once: the next frame
    // comes out the moment its last byte is in, without waiting for the corrupted length's bytes.
    const Bytes a = heartbeat(7);
    const Bytes b = heartbeat(8);
    for (std::size_t at : {std::size_t{3}, std::size_t{4}}) {
      for (unsigned x = 1; x < 256; ++x) {
        Bytes stream = a;
        stream[at] ^= static_cast<std::uint8_t>(x);
        append(stream, b);
        FrameDecoder d;
        std::size_t delivered_after = 0;
        std::vector<Got> got;
        for (std::size_t i = 0; i < stream.size(); ++i) {
          d.feed(std::span(stream).subspan(i, 1), [&](const Frame& f) {
            got.push_back({f.type, Bytes(f.payload.begin(), f.payload.end())});
            delivered_after = i + 1;
          });
        }
        QCOMPARE(got.size(), std::size_t{1});
        QCOMPARE(got[0].payload, (Bytes{8, 0, 0, 0}));
        QCOMPARE(delivered_after, stream.size());
        QCOMPARE(d.counters().length_errors, std::uint64_t{1});
        QCOMPARE(d.counters().bytes_skipped, std::uint64_t{a.size()});
        QCOMPARE(d.buffered(), std::size_t{0});
      }
    }
  }

  void lengthAboveTheMaximumIsRejectedAtOnce() {
    // A header whose check byte is right but whose length is 1025 (sent by a faulty peer).
    Bytes bad{kSync0, kSync1, 0x41, 0x01, 0x04, 0x00};
    const std::uint8_t hdr[3] = {0x41, 0x01, 0x04};
    bad[5] = crc8_header(hdr);
    Bytes stream = bad;
    append(stream, heartbeat(9));
    FrameDecoder d;
    const auto got = decode_all(d, stream, 1);
    QCOMPARE(got.size(), std::size_t{1});
    QCOMPARE(d.counters().length_errors, std::uint64_t{1});
    QCOMPARE(d.counters().crc_errors, std::uint64_t{0});
    QCOMPARE(d.buffered(), std::size_t{0});
  }

  void badCrcRestartsOneByteAfterTheStartMarker() {
    // An outer frame whose payload is a complete inner frame; the outer CRC is broken, so the
    // decoder must find the inner frame inside the bytes it already holds.
    const Bytes inner = heartbeat(42);
    Bytes outer = frame_of(0x41, inner);
    outer.back() ^= 0x01;
    FrameDecoder d;
    const auto got = decode_all(d, outer, 5);
    QCOMPARE(got.size(), std::size_t{1});
    QCOMPARE(got[0].payload, (Bytes{42, 0, 0, 0}));
    QCOMPARE(d.counters().crc_errors, std::uint64_t{1});
    QCOMPARE(d.counters().bytes_skipped, std::uint64_t{kHeaderSize + kCrcSize});
    QCOMPARE(d.counters().resyncs, std::uint64_t{2});  // before the inner frame, and after it
    QVERIFY(counters_consistent(d, got));
  }

  void truncatedFrameLosesOnlyItself() {
    // A target reset mid-frame: a long frame cut after 100 bytes, then normal traffic.
    const Bytes big = frame_of(0x41, Bytes(800, 0x11));
    Bytes stream(big.begin(), big.begin() + 100);
    for (std::uint32_t i = 0; i < 100; ++i) append(stream, heartbeat(i));
    FrameDecoder d;
    const auto got = decode_all(d, stream, 64);
    QCOMPARE(got.size(), std::size_t{100});
    for (std::uint32_t i = 0; i < 100; ++i) QCOMPARE(got[i].payload[0], static_cast<std::uint8_t>(i));
    QCOMPARE(d.counters().crc_errors, std::uint64_t{1});
    QCOMPARE(d.counters().bytes_skipped, std::uint64_t{100});
  }

  void truncatedHeaderExpiresAndTheTrafficBehindItIsDelivered() {
    // A valid header claiming 1024 bytes, cut after its 6 bytes, then heartbeats every 20 ms. Without
    // a time the decoder waits for 1034 bytes (74 heartbeats: 1.5 s); with one it resyncs once the
    // partial frame is older than its timeout, and delivers the heartbeats it held.
    const Bytes big = frame_of(0x41, Bytes(1024, 0x11));
    FrameDecoder d(50000);
    std::vector<Got> got;
    const auto on = [&](const Frame& f) {
      got.push_back({f.type, Bytes(f.payload.begin(), f.payload.end())});
    };
    std::uint64_t t_us = 1000000;
    d.feed(std::span(big).first(kHeaderSize), t_us, on);
    std::uint32_t sent = 0;
    std::uint64_t first_delivery_us = 0;
    for (; sent < 20; ++sent) {
      t_us += 20000;
      const Bytes hb = heartbeat(sent);
      d.feed(hb, t_us, on);
      if (!got.empty() && first_delivery_us == 0) first_delivery_us = t_us;
    }
    QCOMPARE(d.counters().timeouts, std::uint64_t{1});
    QCOMPARE(got.size(), std::size_t{sent});  // every heartbeat, none lost
    for (std::uint32_t i = 0; i < sent; ++i) QCOMPARE(got[i].payload[0], static_cast<std::uint8_t>(i));
    // Delivered at the first arrival more than 50 ms after the header: 60 ms (3 heartbeats held).
    QCOMPARE(first_delivery_us, std::uint64_t{1000000 + 60000});
    QCOMPARE(d.counters().bytes_skipped, std::uint64_t{kHeaderSize});
    QVERIFY(counters_consistent(d, got));

    // The same stream without a time (or with the timeout off) holds them all back.
    FrameDecoder off(0);
    std::vector<Got> none;
    off.feed(std::span(big).first(kHeaderSize), 0, [&](const Frame&) { none.push_back({}); });
    for (std::uint32_t i = 0; i < 20; ++i)
      off.feed(heartbeat(i), 20000u * (i + 1), [&](const Frame&) { none.push_back({}); });
    QVERIFY(none.empty());
    QCOMPARE(off.counters().timeouts, std::uint64_t{0});
  }

  void aFrameCompletedLateIsStillDelivered() {
    // Its rest arrives after the timeout, in one piece: decoded before anything expires.
    const Bytes hb = heartbeat(9);
    FrameDecoder d(50000);
    std::vector<Got> got;
    const auto on = [&](const Frame& f) {
      got.push_back({f.type, Bytes(f.payload.begin(), f.payload.end())});
    };
    d.feed(std::span(hb).first(7), 0, on);
    d.feed(std::span(hb).subspan(7), 500000, on);
    QCOMPARE(got.size(), std::size_t{1});
    QCOMPARE(d.counters().timeouts, std::uint64_t{0});
    // expire() alone, on a stale partial frame with nothing behind it: discarded, counted.
    d.feed(std::span(hb).first(8), 600000, on);
    QVERIFY(!d.expire(640000, on));
    QVERIFY(d.expire(650001, on));
    QCOMPARE(d.counters().timeouts, std::uint64_t{1});
    QCOMPARE(got.size(), std::size_t{1});
    QVERIFY(counters_consistent(d, got));
  }

  void writeTakesWhatFits() {
    FrameDecoder d;
    const Bytes junk(3 * FrameDecoder::kBufferSize, 0x00);
    QCOMPARE(d.write(junk), FrameDecoder::kBufferSize);
    QCOMPARE(d.write(junk), std::size_t{0});
    QVERIFY(!d.poll());  // all garbage: discarded
    QCOMPARE(d.buffered(), std::size_t{0});
    QCOMPARE(d.write(junk), FrameDecoder::kBufferSize);
    d.reset();
    QCOMPARE(d.buffered(), std::size_t{0});
    const Bytes hb = heartbeat(3);
    QCOMPARE(d.write(hb), hb.size());
    const auto f = d.poll();
    QVERIFY(f.has_value());
    QCOMPARE(f->type, std::uint8_t{0x02});
    QVERIFY(!d.poll());
    QCOMPARE(d.counters().bytes, std::uint64_t{2 * FrameDecoder::kBufferSize + hb.size()});
  }

  void onePercentCorruptionOverTenThousandFrames() {
    std::mt19937 rng(2024);
    constexpr std::uint32_t kFrames = 10000;
    std::vector<Bytes> sent(kFrames);
    std::vector<std::size_t> offset(kFrames);
    Bytes stream;
    for (std::uint32_t i = 0; i < kFrames; ++i) {
      Bytes f(kMaxFrameSize);
      if (i % 3 == 0) {
        f.resize(encode_message(Heartbeat{i}, f));
      } else {
        Telemetry t;
        t.sequence = i;
        t.tick = std::uint64_t{i} * 40;
        t.decimation = 2;
        const bool large = rng() % 10 == 0;
        t.channel_count = static_cast<std::uint8_t>(1 + rng() % (large ? 12 : 4));
        t.sample_count =
            static_cast<std::uint8_t>(1 + rng() % (large ? max_samples_per_frame(t.channel_count) : 6));
        for (std::size_t k = 0; k < std::size_t{t.channel_count} * t.sample_count; ++k)
          t.values[k] = static_cast<float>(static_cast<int>(rng() % 20001) - 10000) * 1e-3f;
        f.resize(encode_message(t, f));
      }
      QVERIFY(!f.empty());
      offset[i] = stream.size();
      append(stream, f);
      sent[i] = f;
    }
    stream.resize(stream.size() + kMaxFrameSize, 0x00);  // idle line: lets a last false candidate fail
    // Corrupt 1 % of the bytes (each changed to a different value) and note which frames survive.
    std::vector<bool> intact(kFrames, true);
    std::size_t corrupted = 0;
    for (std::size_t k = 0; k < stream.size(); ++k) {
      if (rng() % 100 != 0) continue;
      stream[k] ^= static_cast<std::uint8_t>(1 + rng() % 255);
      ++corrupted;
      const auto it = std::upper_bound(offset.begin(), offset.end(), k);
      const std::size_t i = static_cast<std::size_t>(it - offset.begin()) - 1;
      if (k < offset[i] + sent[i].size()) intact[i] = false;
    }
    QVERIFY(corrupted > stream.size() / 200);
    FrameDecoder d;
    std::vector<bool> delivered(kFrames, false);
    std::size_t count = 0;
    std::size_t pos = 0;
    while (pos < stream.size()) {
      const std::size_t n = std::min<std::size_t>(1 + rng() % 300, stream.size() - pos);
      d.feed(std::span(stream).subspan(pos, n), [&](const Frame& f) {
        ++count;
        // Every delivered frame is one that was sent, unchanged, delivered once.
        std::uint32_t id = 0;
        Heartbeat hb;
        Telemetry t;
        if (decode_message(f, hb) == DecodeStatus::ok) {
          id = hb.counter;
        } else {
          QCOMPARE(decode_message(f, t), DecodeStatus::ok);
          id = t.sequence;
        }
        QVERIFY(id < kFrames);
        QVERIFY(!delivered[id]);
        delivered[id] = true;
        QCOMPARE(Bytes(f.payload.begin(), f.payload.end()),
                 Bytes(sent[id].begin() + kHeaderSize, sent[id].end() - kCrcSize));
      });
      pos += n;
    }
    // ... and every frame that was not hit arrived.
    std::size_t n_intact = 0;
    for (std::uint32_t i = 0; i < kFrames; ++i) {
      n_intact += intact[i] ? 1 : 0;
      if (intact[i]) QVERIFY2(delivered[i], qPrintable(QString("frame %1 intact but lost").arg(i)));
    }
    QCOMPARE(count, n_intact);
    QVERIFY(n_intact > kFrames / 4 && n_intact < kFrames);
    const DecoderCounters& c = d.counters();
    QCOMPARE(c.frames, std::uint64_t{n_intact});
    QVERIFY(c.crc_errors > 100);
    QVERIFY(c.length_errors > 100);
    QVERIFY(c.resyncs > 100);
    QCOMPARE(c.bytes, std::uint64_t{stream.size()});
    qInfo("%zu corrupted bytes, %zu of %u frames intact; crc errors %llu, length errors %llu, resyncs %llu",
          corrupted, n_intact, kFrames, static_cast<unsigned long long>(c.crc_errors),
          static_cast<unsigned long long>(c.length_errors), static_cast<unsigned long long>(c.resyncs));
  }
};

QTEST_APPLESS_MAIN(TestProtocolFrame)
#include "test_protocol_frame.moc"
