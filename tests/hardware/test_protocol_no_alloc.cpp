// Encoding and decoding allocate nothing: every global operator new of this binary is replaced by a
// counting version (as in tests/control/test_control_no_alloc.cpp), and encoding 10^5 frames of every
// kind, feeding them through a FrameDecoder in uneven chunks and decoding each into its struct must
// leave the count unchanged. A std::vector made in the test proves the counter sees allocations.
#include <QTest>
#include <array>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <vector>

#include "hardware/protocol/frame.h"
#include "hardware/protocol/messages.h"
#include "hardware/protocol/schema.h"
#include "hardware/protocol/sequence.h"

#include "tests/support/counting_new.h"

using namespace smc::protocol;

namespace {

// Static storage: the frames, the stream buffer and the messages live outside the heap.
std::array<std::uint8_t, 64 * kMaxFrameSize> g_stream;
Telemetry g_tele;
Telemetry g_tele_in;
TelemetryHeader g_header;
TelemetryHeader g_header_in;
FrameDecoder g_decoder;

}  // namespace

class TestProtocolNoAlloc : public QObject {
  Q_OBJECT
 private slots:
  void counterCounts() {
    volatile std::size_t n = 1000;
    const long before = g_allocations.load();
    {
      std::vector<double> v(n, 1.0);
      g_sink = v.data();
    }
    QCOMPARE(g_allocations.load() - before, 1L);
  }

  void codecAllocatesNothing() {
    g_header.channel_count = 12;
    for (std::size_t c = 0; c < 12; ++c) {
      g_header.channels[c].name.assign("channel");
      g_header.channels[c].unit.assign("A");
    }
    g_tele.decimation = 2;
    g_tele.channel_count = 12;
    g_tele.sample_count = 21;
    SequenceTracker seq;
    std::uint64_t decoded = 0, checksum = 0;
    const std::uint32_t hash = schema_hash();
    const long before = g_allocations.load();
    constexpr std::uint32_t kFrames = 100000;
    std::uint32_t i = 0;
    while (i < kFrames) {
      // Encode a batch of frames of every kind into the stream buffer ...
      std::size_t used = 0;
      for (int k = 0; k < 48 && i < kFrames; ++k, ++i) {
        const std::span<std::uint8_t> out(g_stream.data() + used, g_stream.size() - used);
        std::size_t size = 0;
        switch (i % 8) {
          case 0: {
            Hello h;
            h.schema_hash = hash;
            h.firmware_id.assign("smc-target 0.2.0");
            size = encode_message(h, out);
            break;
          }
          case 1:
            size = encode_message(Heartbeat{i}, out);
            break;
          case 2:
            size = encode_message(ParamWrite{{ParamTable::drive, 3}, 1.0 * i}, out);
            break;
          case 3:
            size = encode_message(ParamValue{{ParamTable::drive, 3}, ParamStatus::ok, 1.0 * i}, out);
            break;
          case 4:
            size = encode_message(Status{}, out);
            break;
          case 5:
            size = encode_message(g_header, out);
            break;
          case 6:
            size = encode_message(SetReference{}, out);
            break;
          default:
            g_tele.sequence = i;
            g_tele.tick = 2ull * i;
            for (std::size_t v = 0; v < 12 * 21; ++v) g_tele.values[v] = static_cast<float>(i + v);
            size = encode_message(g_tele, out);
            break;
        }
        QVERIFY(size > 0);
        used += size;
      }
      // ... and decode it in uneven chunks.
      for (std::size_t pos = 0; pos < used;) {
        const std::size_t n = std::min<std::size_t>(1 + (pos * 7919) % 700, used - pos);
        g_decoder.feed(std::span<const std::uint8_t>(g_stream.data() + pos, n), [&](const Frame& f) {
          ++decoded;
          switch (static_cast<MsgType>(f.type)) {
            case MsgType::hello: {
              Hello h;
              if (decode_message(f, h) == DecodeStatus::ok && check_hello(h, h) == HandshakeResult::same_role)
                ++checksum;
              break;
            }
            case MsgType::heartbeat: {
              Heartbeat h;
              if (decode_message(f, h) == DecodeStatus::ok) checksum += h.counter;
              break;
            }
            case MsgType::param_write: {
              ParamWrite m;
              if (decode_message(f, m) == DecodeStatus::ok) ++checksum;
              break;
            }
            case MsgType::param_value: {
              ParamValue m;
              if (decode_message(f, m) == DecodeStatus::ok) ++checksum;
              break;
            }
            case MsgType::status: {
              Status m;
              if (decode_message(f, m) == DecodeStatus::ok) ++checksum;
              break;
            }
            case MsgType::telemetry_header:
              if (decode_message(f, g_header_in) == DecodeStatus::ok) ++checksum;
              break;
            case MsgType::set_reference: {
              SetReference m;
              if (decode_message(f, m) == DecodeStatus::ok) ++checksum;
              break;
            }
            case MsgType::telemetry:
              if (decode_message(f, g_tele_in) == DecodeStatus::ok) {
                seq.on_sequence(g_tele_in.sequence);
                ++checksum;
              }
              break;
            default:
              break;
          }
        });
        pos += n;
      }
    }
    const long during = g_allocations.load() - before;
    QCOMPARE(during, 0L);
    QCOMPARE(decoded, std::uint64_t{kFrames});
    QCOMPARE(g_decoder.counters().crc_errors + g_decoder.counters().length_errors, std::uint64_t{0});
    QVERIFY(checksum > kFrames);
    QCOMPARE(seq.received(), std::uint64_t{kFrames / 8});
    QCOMPARE(seq.lost(), std::uint64_t{7 * (kFrames / 8 - 1)});  // telemetry every 8th frame: gaps of 7
  }
};

QTEST_APPLESS_MAIN(TestProtocolNoAlloc)
#include "test_protocol_no_alloc.moc"
