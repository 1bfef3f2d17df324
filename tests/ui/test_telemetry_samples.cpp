// The channel -> model::Sample mapping of hardware runs (ui/telemetry_samples.h): names, units,
// scale, ticks -> t, unknown channels, derived errors, malformed blocks.
#include <QTest>
#include <cmath>
#include <numbers>

#include "ui/telemetry_samples.h"

using smc::hardware::ChannelInfo;
using smc::hardware::TelemetryBlock;
using smc::model::Sample;
using smc::ui::append_samples;
using smc::ui::map_channels;

namespace {

TelemetryBlock block(int channels, std::initializer_list<double> values, std::uint64_t first_tick = 0,
                     std::uint32_t decimation = 1) {
  TelemetryBlock b;
  b.channel_count = channels;
  b.values = QVector<double>(values);
  b.sample_count = static_cast<int>(b.values.size()) / channels;
  b.first_tick = first_tick;
  b.decimation = decimation;
  return b;
}

}  // namespace

class TestTelemetrySamples : public QObject {
  Q_OBJECT
 private slots:
  void names_map_to_fields_and_the_rest_is_nan() {
    const QVector<ChannelInfo> ch = {{"theta_err", "rad", 1.0f},
                                     {"bogus", "V", 1.0f},
                                     {"i_qse_ref", "A", 1.0f},
                                     {"t", "s", 1.0f},  // time is the tick's, never a channel
                                     {"s", "", 1.0f}};  // no unit: read as the column's
    const auto m = map_channels(ch);
    QCOMPARE(m.mapped(), 3);
    QCOMPARE(m.ignored.size(), 2);
    QVERIFY2(m.ignored[0].startsWith("bogus [V]"), qPrintable(m.ignored.join('|')));
    QVERIFY2(m.ignored[1].startsWith("t [s]"), qPrintable(m.ignored.join('|')));
    std::vector<Sample> out;
    QVERIFY(append_samples(m, block(5, {0.25, 99.0, -3.5, 42.0, 0.125}), 0, 5000.0, 0.0, out));
    QCOMPARE(out.size(), std::size_t{1});
    const Sample& s = out[0];
    QCOMPARE(s.theta_err_rad, 0.25);
    QCOMPARE(s.i_qse_ref_A, -3.5);
    QCOMPARE(s.s_rad_per_s, 0.125);
    QCOMPARE(s.t_s, 0.0);  // not the "t" channel's 42
    QVERIFY(std::isnan(s.theta_rad));
    QVERIFY(std::isnan(s.omega_err_rad_per_s));
    QVERIFY(std::isnan(s.T_e_N_m));
    QVERIFY(std::isnan(s.psi_r_Wb));
    QCOMPARE(s.flags, 0u);
  }

  void the_target_channels_all_map() {
    // smc-target's 12 channels (app/target_backend.h), units from kSampleColumns.
    const char* names[] = {"theta_ref", "theta", "omega_ref", "omega", "theta_err", "omega_err",
                           "i_qse_ref", "i_qse", "i_dse",     "s",     "v_dse",     "v_qse"};
    QVector<ChannelInfo> ch;
    for (const char* n : names)
      for (const auto& c : smc::model::kSampleColumns)
        if (std::string_view(c.name) == n) ch.push_back({n, c.unit, 1.0f});
    QCOMPARE(ch.size(), 12);
    const auto m = map_channels(ch);
    QCOMPARE(m.mapped(), 12);
    QVERIFY(m.ignored.isEmpty());
    QVERIFY(!m.derive_theta_err);
  }

  void units_are_converted_or_refused() {
    const QVector<ChannelInfo> ch = {{"theta", "deg", 1.0f},
                                     {"omega", "rpm", 1.0f},
                                     {"i_qse", "mA", 1.0f},
                                     {"omega_ref", "deg/s", 1.0f},
                                     {"theta_ref", "V", 1.0f}};  // wrong unit: ignored, not guessed
    const auto m = map_channels(ch);
    QCOMPARE(m.mapped(), 4);
    QCOMPARE(m.ignored.size(), 1);
    QVERIFY2(m.ignored[0].contains("unit is not rad"), qPrintable(m.ignored[0]));
    std::vector<Sample> out;
    QVERIFY(append_samples(m, block(5, {180.0, 60.0, 1500.0, 90.0, 7.0}), 0, 1000.0, 0.0, out));
    QCOMPARE(out[0].theta_rad, std::numbers::pi);
    QCOMPARE(out[0].omega_rad_per_s, 2.0 * std::numbers::pi);
    QCOMPARE(out[0].i_qse_A, 1.5);
    QCOMPARE(out[0].omega_ref_rad_per_s, std::numbers::pi / 2.0);
    QVERIFY(std::isnan(out[0].theta_ref_rad));
    QVERIFY(!m.derive_theta_err);  // theta_ref is not sent: no error to derive
  }

  void scale_is_not_applied_twice() {
    // TargetLink delivers physical values (wire * scale); the mapping must not scale again.
    const auto m = map_channels({{"i_qse_ref", "A", 0.5f}});
    std::vector<Sample> out;
    QVERIFY(append_samples(m, block(1, {2.0}), 0, 1000.0, 0.0, out));
    QCOMPARE(out[0].i_qse_ref_A, 2.0);
  }

  void ticks_give_time_from_the_first_tick_of_the_run() {
    const auto m = map_channels({{"theta_err", "rad", 1.0f}});
    std::vector<Sample> out;
    // Run started at tick 1000; a block at tick 1010, decimation 2, 5000 Hz.
    QVERIFY(append_samples(m, block(1, {1.0, 2.0, 3.0}, 1010, 2), 1000, 5000.0, 0.0, out));
    QCOMPARE(out.size(), std::size_t{3});
    QCOMPARE(out[0].t_s, 10.0 / 5000.0);
    QCOMPARE(out[1].t_s, 12.0 / 5000.0);
    QCOMPARE(out[2].t_s, 14.0 / 5000.0);
    QCOMPARE(out[2].theta_err_rad, 3.0);
    // The simulated run's start (a pre-roll) offsets every time.
    out.clear();
    QVERIFY(append_samples(m, block(1, {1.0}, 1000), 1000, 5000.0, -0.5, out));
    QCOMPARE(out[0].t_s, -0.5);
    // A sample before the run's first tick keeps a (negative) time instead of wrapping.
    out.clear();
    QVERIFY(append_samples(m, block(1, {1.0}, 995), 1000, 5000.0, 0.0, out));
    QCOMPARE(out[0].t_s, -5.0 / 5000.0);
    // Large ticks (u64, hours of running) stay exact relative to the run.
    out.clear();
    const std::uint64_t t0 = (1ull << 40) + 3;
    QVERIFY(append_samples(m, block(1, {1.0}, t0 + 5000), t0, 5000.0, 0.0, out));
    QCOMPARE(out[0].t_s, 1.0);
  }

  void errors_are_derived_when_only_their_operands_are_sent() {
    const auto m = map_channels({{"theta_ref", "rad", 1.0f},
                                 {"theta", "rad", 1.0f},
                                 {"omega_ref", "rad/s", 1.0f},
                                 {"omega", "rad/s", 1.0f}});
    QVERIFY(m.derive_theta_err);
    QVERIFY(m.derive_omega_err);
    std::vector<Sample> out;
    QVERIFY(append_samples(m, block(4, {1.0, 1.25, 2.0, 1.5}), 0, 1000.0, 0.0, out));
    QCOMPARE(out[0].theta_err_rad, 0.25);  // measured - reference, as the simulation defines it
    QCOMPARE(out[0].omega_err_rad_per_s, -0.5);
  }

  void duplicates_and_mismatched_blocks_are_not_interpreted() {
    const auto m = map_channels({{"theta", "rad", 1.0f}, {"theta", "deg", 1.0f}});
    QCOMPARE(m.mapped(), 1);
    QVERIFY2(m.ignored.size() == 1 && m.ignored[0].contains("duplicate"), qPrintable(m.ignored.join('|')));
    std::vector<Sample> out;
    QVERIFY(!append_samples(m, block(3, {1.0, 2.0, 3.0}), 0, 1000.0, 0.0, out));  // 3 channels, not 2
    QVERIFY(!append_samples(m, block(2, {1.0, 2.0}), 0, 0.0, 0.0, out));          // no tick rate
    QVERIFY(out.empty());
  }
};

QTEST_GUILESS_MAIN(TestTelemetrySamples)
#include "test_telemetry_samples.moc"
