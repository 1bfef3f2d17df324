// The SPSC ring: capacity rounding, full/empty behaviour, and order and completeness of 2 million
// items passed between two threads through a small ring (run under TSan to check the fences).
#include <QTest>
#include <thread>

#include "ui/spsc_ring.h"

class TestSpscRing : public QObject {
  Q_OBJECT
 private slots:
  void capacityAndFull() {
    smc::ui::SpscRing<int> r(5);
    QCOMPARE(r.capacity(), std::size_t{8});
    for (int i = 0; i < 8; ++i) QVERIFY(r.push(i));
    QVERIFY(!r.push(99));
    int out[16];
    QCOMPARE(r.pop_bulk(out, 3), std::size_t{3});
    QCOMPARE(out[0], 0);
    QCOMPARE(out[2], 2);
    QVERIFY(r.push(8));
    QCOMPARE(r.pop_bulk(out, 16), std::size_t{6});
    QCOMPARE(out[5], 8);
    QCOMPARE(r.pop_bulk(out, 16), std::size_t{0});
  }
  void twoThreadsKeepOrder() {
    smc::ui::SpscRing<long> r(64);
    constexpr long kN = 2'000'000;
    std::thread producer([&] {
      for (long i = 0; i < kN; ++i)
        while (!r.push(i)) std::this_thread::yield();
    });
    long expected = 0;
    long buf[37];
    bool ordered = true;
    while (expected < kN) {
      const auto n = r.pop_bulk(buf, 37);
      for (std::size_t k = 0; k < n; ++k) ordered = ordered && buf[k] == expected++;
      if (n == 0) std::this_thread::yield();
    }
    producer.join();
    QVERIFY(ordered);
    QCOMPARE(r.size(), std::size_t{0});
  }
};

QTEST_MAIN(TestSpscRing)
#include "test_spsc_ring.moc"
