// The control step allocates nothing: every global operator new of this binary is replaced by a
// counting version, and 10^6 position_controller_step calls over every ControllerKind must leave
// the count unchanged. A std::vector made in the test proves the counter sees allocations.
#include <QTest>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "control/controller_params.h"
#include "control/position_controller.h"

#include "tests/support/counting_new.h"

using namespace smc::control;

class TestControlNoAlloc : public QObject {
  Q_OBJECT
 private slots:
  void counterCounts() {
    // Each allocation escapes through a volatile, so the compiler may not elide the new/delete pair.
    volatile std::size_t n = 1000;
    long before = g_allocations.load();
    {
      std::vector<double> v(n, 1.0);
      g_sink = v.data();
    }
    QCOMPARE(g_allocations.load() - before, 1L);
    before = g_allocations.load();
    int* one = new int(3);
    g_sink = one;
    delete one;
    auto* aligned = new (std::align_val_t{64}) double[4];
    g_sink = aligned;
    ::operator delete[](aligned, std::align_val_t{64});
    char* nothrow = new (std::nothrow) char[16];
    g_sink = nothrow;
    delete[] nothrow;
    QCOMPARE(g_allocations.load() - before, 3L);
  }

  void stepAllocatesNothing() {
    ControllerGains gains{};
    gains.hosm_s0_rad_per_s = 2.0;  // exercise the s0 clause too
    PositionControllerState state;
    const double dt_s = 2e-4;
    double checksum = 0.0;
    long saturated = 0;
    const long before = g_allocations.load();
    for (long k = 0; k < 1000000; ++k) {
      const auto kind = kAllControllerKinds[static_cast<std::size_t>(k) % kControllerCount];
      const double t = static_cast<double>(k) * dt_s;
      // References and measurements that sweep s through zero and into the current limit.
      const PositionControllerIn in{2.5 * (1.0 - std::cos(t)), 2.5 * std::sin(t),
                                    2.5 * (1.0 - std::cos(t)) + 0.3 * std::sin(7.0 * t),
                                    2.5 * std::sin(t) + 4.0 * std::cos(3.0 * t)};
      if (k % 250000 == 0) gains.hosm_form = gains.hosm_form == 0.0 ? 1.0 : 0.0;
      const auto out = position_controller_step(kind, gains, state, in, dt_s);
      checksum += out.i_qse_ref_A + out.s_rad_per_s;
      saturated += out.saturated ? 1 : 0;
    }
    const long during = g_allocations.load() - before;
    QCOMPARE(during, 0L);
    QVERIFY(std::isfinite(checksum));
    QVERIFY(saturated > 0 && saturated < 1000000);  // the sweep reached the limit and left it
  }
};

QTEST_APPLESS_MAIN(TestControlNoAlloc)
#include "test_control_no_alloc.moc"
