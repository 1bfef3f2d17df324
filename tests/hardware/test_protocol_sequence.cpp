// Lost-frame counting from telemetry sequence numbers: in order, gaps, wrap-around of the u32,
// gaps across the wrap, duplicates and a restarted target.
#include <QTest>
#include <cstdint>

#include "hardware/protocol/sequence.h"

using namespace smc::protocol;

class TestProtocolSequence : public QObject {
  Q_OBJECT
 private slots:
  void inOrderLosesNothing() {
    SequenceTracker t;
    for (std::uint32_t s = 0; s < 1000; ++s) QCOMPARE(t.on_sequence(s), 0u);
    QCOMPARE(t.received(), std::uint64_t{1000});
    QCOMPARE(t.lost(), std::uint64_t{0});
    QCOMPARE(t.gaps(), std::uint64_t{0});
  }

  void firstNumberOnlySetsTheExpectation() {
    SequenceTracker t;
    QCOMPARE(t.on_sequence(12345), 0u);  // joining a stream midway is no loss
    QCOMPARE(t.on_sequence(12346), 0u);
    QCOMPARE(t.lost(), std::uint64_t{0});
  }

  void gapsAreCounted() {
    SequenceTracker t;
    t.on_sequence(0);
    t.on_sequence(1);
    QCOMPARE(t.on_sequence(4), 2u);  // 2 and 3 lost
    QCOMPARE(t.on_sequence(5), 0u);
    QCOMPARE(t.on_sequence(15), 9u);  // 6..14 lost
    QCOMPARE(t.lost(), std::uint64_t{11});
    QCOMPARE(t.gaps(), std::uint64_t{2});
    QCOMPARE(t.received(), std::uint64_t{5});
  }

  void wrapAroundIsNotALoss() {
    SequenceTracker t;
    for (const std::uint32_t s : {0xFFFFFFFDu, 0xFFFFFFFEu, 0xFFFFFFFFu, 0u, 1u, 2u})
      QCOMPARE(t.on_sequence(s), 0u);
    QCOMPARE(t.lost(), std::uint64_t{0});
    QCOMPARE(t.out_of_order(), std::uint64_t{0});
  }

  void gapAcrossTheWrap() {
    SequenceTracker t;
    t.on_sequence(0xFFFFFFFEu);
    QCOMPARE(t.on_sequence(1u), 2u);  // 0xFFFFFFFF and 0 lost
    t.on_sequence(0xFFFFFFF0u - 1u);  // far behind: out of order, tracking resumes there
    QCOMPARE(t.out_of_order(), std::uint64_t{1});
    QCOMPARE(t.on_sequence(0xFFFFFFF0u), 0u);
    QCOMPARE(t.on_sequence(0x00000003u), 18u);  // 0xFFFFFFF1 .. 0xFFFFFFFF (15) and 0, 1, 2 (3)
    QCOMPARE(t.lost(), std::uint64_t{2 + 18});
    QCOMPARE(t.gaps(), std::uint64_t{2});
  }

  void duplicatesAndRestartsAreNotLosses() {
    SequenceTracker t;
    t.on_sequence(100);
    t.on_sequence(101);
    QCOMPARE(t.on_sequence(101), 0u);  // duplicate
    QCOMPARE(t.on_sequence(102), 0u);
    QCOMPARE(t.on_sequence(0), 0u);  // the target restarted its numbering
    QCOMPARE(t.on_sequence(1), 0u);
    QCOMPARE(t.out_of_order(), std::uint64_t{2});
    QCOMPARE(t.lost(), std::uint64_t{0});
    t.restart();  // a new run may start anywhere
    QCOMPARE(t.on_sequence(500), 0u);
    QCOMPARE(t.lost(), std::uint64_t{0});
    QCOMPARE(t.received(), std::uint64_t{7});
    t.reset();
    QCOMPARE(t.received(), std::uint64_t{0});
  }
};

QTEST_APPLESS_MAIN(TestProtocolSequence)
#include "test_protocol_sequence.moc"
