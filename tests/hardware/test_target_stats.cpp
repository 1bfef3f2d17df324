// The figures derived from STATS (hardware/target_stats.h): load, cost and jitter in µs, stack use,
// and "not reported" (nullopt) for the zeros of what a target cannot measure.
#include <QTest>

#include "hardware/target_stats.h"

using namespace smc;
using namespace smc::hardware;

class TestTargetStats : public QObject {
  Q_OBJECT
 private slots:
  void a_microcontroller_profile() {
    // A 168 MHz Cortex-M4F, 10 kHz control interrupt: 5040 cycles = 30 µs = 30 % of the 100 µs period.
    protocol::TargetStats s;
    s.clock_Hz = 168000000;
    s.control_Hz = 10000;
    s.control_ticks = 123456;
    s.cycles_mean = 5040;
    s.cycles_max = 16800;  // 100 µs: the whole period
    s.cycles_last = 4200;
    s.jitter_max_cycles = 84;
    s.stack_used_bytes = 1024;
    s.stack_size_bytes = 4096;
    const StatsFigures f = derive_figures(s);
    QVERIFY(f.tick_budget_us && f.cost_mean_us && f.cost_max_us && f.cost_last_us);
    QCOMPARE(*f.tick_budget_us, 100.0);
    QCOMPARE(*f.cost_mean_us, 30.0);
    QCOMPARE(*f.cost_max_us, 100.0);
    QCOMPARE(*f.cost_last_us, 25.0);
    QVERIFY(f.load_mean_pct && f.load_max_pct);
    QCOMPARE(*f.load_mean_pct, 30.0);
    QCOMPARE(*f.load_max_pct, 100.0);
    QVERIFY(f.jitter_max_us);
    QCOMPARE(*f.jitter_max_us, 0.5);
    QVERIFY(f.stack_use_pct);
    QCOMPARE(*f.stack_use_pct, 25.0);
    QCOMPARE(QString::fromLatin1(cycle_unit(s.clock_Hz)), QStringLiteral("cycles"));
  }

  void smc_target_reports_wall_ns_and_no_stack_or_jitter() {
    protocol::TargetStats s;
    s.clock_Hz = 1000000000;
    s.control_Hz = 5000;
    s.cycles_mean = 2000;  // 2 µs of a 200 µs tick: 1 %
    s.cycles_max = 50000;
    s.cycles_last = 1500;
    const StatsFigures f = derive_figures(s);
    QCOMPARE(*f.tick_budget_us, 200.0);
    QCOMPARE(*f.cost_mean_us, 2.0);
    QCOMPARE(*f.load_mean_pct, 1.0);
    QCOMPARE(*f.load_max_pct, 25.0);
    QVERIFY(!f.jitter_max_us);
    QVERIFY(!f.stack_use_pct);
    QCOMPARE(QString::fromLatin1(cycle_unit(s.clock_Hz)), QStringLiteral("ns"));
  }

  void zeros_are_not_reported() {
    const StatsFigures none = derive_figures(protocol::TargetStats{});
    QVERIFY(!none.tick_budget_us && !none.cost_mean_us && !none.cost_max_us && !none.cost_last_us);
    QVERIFY(!none.load_mean_pct && !none.load_max_pct && !none.jitter_max_us && !none.stack_use_pct);
    // No clock rate: counts without a unit give neither µs nor load.
    protocol::TargetStats s;
    s.control_Hz = 5000;
    s.cycles_mean = 100;
    const StatsFigures f = derive_figures(s);
    QVERIFY(f.tick_budget_us);
    QVERIFY(!f.cost_mean_us && !f.load_mean_pct);
    // No control rate: µs, but no load.
    s.control_Hz = 0;
    s.clock_Hz = 1000000;
    const StatsFigures g = derive_figures(s);
    QVERIFY(g.cost_mean_us && !g.load_mean_pct && !g.tick_budget_us);
    QCOMPARE(*g.cost_mean_us, 100.0);
    // A stack size without a high-water mark (or the other way round) is no figure.
    s.stack_size_bytes = 4096;
    QVERIFY(!derive_figures(s).stack_use_pct);
    QVERIFY(!load_pct(0, 5000, 1000000));
    QVERIFY(!cycles_to_us(10, 0));
  }

  void extreme_counts_do_not_overflow() {
    // u32 products overflow; the helper computes in double.
    const auto load = load_pct(0xFFFFFFFFu, 0xFFFFFFFFu, 1);
    QVERIFY(load && *load > 1e20);
    QCOMPARE(*cycles_to_us(0xFFFFFFFFu, 0xFFFFFFFFu), 1e6);
  }
};

QTEST_APPLESS_MAIN(TestTargetStats)
#include "test_target_stats.moc"
