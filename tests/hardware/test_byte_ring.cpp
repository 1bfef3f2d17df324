// The firmware's interrupt/main-loop byte ring (hardware/firmware/byte_ring.h), compiled for the host:
// partial pushes and pops, wrap-around of the free-running indices, full and empty, and a producer
// and a consumer thread moving 2 MB in pieces of varying size with every byte arriving in order
// (the interrupt/main-loop situation, which ThreadSanitizer checks too).
#include <QTest>

#include <array>
#include <cstdint>
#include <thread>

#include "hardware/firmware/byte_ring.h"

using smc::fw::ByteRing;

class TestByteRing : public QObject {
  Q_OBJECT
 private slots:
  void pushPopPartial() {
    ByteRing<8> r;
    QCOMPARE(r.capacity(), std::size_t{8});
    QVERIFY(r.empty());
    const std::array<std::uint8_t, 10> in{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    QCOMPARE(r.push(in), std::size_t{8});  // what fits
    QCOMPARE(r.free(), std::size_t{0});
    QVERIFY(!r.push(std::uint8_t{11}));
    std::array<std::uint8_t, 3> out{};
    QCOMPARE(r.pop(out), std::size_t{3});
    QCOMPARE(out, (std::array<std::uint8_t, 3>{1, 2, 3}));
    QCOMPARE(r.size(), std::size_t{5});
    QCOMPARE(r.push(std::span(in).subspan(8)), std::size_t{2});
    std::array<std::uint8_t, 16> rest{};
    QCOMPARE(r.pop(rest), std::size_t{7});
    QCOMPARE(rest[0], std::uint8_t{4});
    QCOMPARE(rest[6], std::uint8_t{10});
    std::uint8_t b = 0;
    QVERIFY(!r.pop(b));
  }

  void wrapsAround() {
    ByteRing<16> r;
    std::uint8_t next_in = 0, next_out = 0;
    for (int round = 0; round < 100000; ++round) {  // the indices pass 2^20: wrap of the buffer, not of u32
      std::array<std::uint8_t, 5> in{};
      for (auto& v : in) v = next_in++;
      QCOMPARE(r.push(in), std::size_t{5});
      std::array<std::uint8_t, 5> out{};
      QCOMPARE(r.pop(out), std::size_t{5});
      for (const auto v : out) QCOMPARE(v, next_out++);
    }
    QVERIFY(r.empty());
  }

  void producerAndConsumerThreads() {
    static ByteRing<256> r;
    constexpr std::size_t kBytes = 2'000'000;
    std::thread producer([] {
      std::size_t sent = 0;
      std::array<std::uint8_t, 37> chunk{};
      while (sent < kBytes) {
        // Chunks of varying size (never 0, never past the end: a remainder below sent % 7 is sent whole).
        const std::size_t want = std::min(chunk.size(), kBytes - sent);
        const std::size_t n = want > sent % 7 ? want - sent % 7 : want;
        for (std::size_t i = 0; i < n; ++i) chunk[i] = static_cast<std::uint8_t>((sent + i) * 131u);
        sent += r.push(std::span(chunk.data(), n));
      }
    });
    std::size_t received = 0;
    bool in_order = true;
    std::array<std::uint8_t, 53> buf{};
    while (received < kBytes) {
      const std::size_t n = r.pop(buf);
      for (std::size_t i = 0; i < n; ++i)
        in_order = in_order && buf[i] == static_cast<std::uint8_t>((received + i) * 131u);
      received += n;
    }
    producer.join();
    QVERIFY(in_order);
    QCOMPARE(received, kBytes);
    QVERIFY(r.empty());
  }
};

QTEST_GUILESS_MAIN(TestByteRing)
#include "test_byte_ring.moc"
