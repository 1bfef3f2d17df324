// libFuzzer target of the CSV readers: reference tables (model/reference_table.h) and load profiles
// (model/load.h). The first byte picks the reader; the rest is the text. Checked (trapping on
// failure, under ASan/UBSan): nothing throws; an accepted table holds only values within its stated
// bounds, with strictly increasing time, and the reference evaluated from it is finite everywhere;
// an accepted profile is finite and bounded, and so is its torque at any time.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <variant>

#include "control/reference.h"
#include "model/load.h"
#include "model/reference_table.h"

using namespace smc;
using namespace smc::model;

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

bool within(double v, double bound) {
  return std::abs(v) <= bound;  // false for NaN
}

void check_table(const OwnedReferenceTable& tb) {
  const std::size_t n = tb.t.size();
  check(n >= 2 && tb.theta.size() == n && tb.omega.size() == n && tb.alpha.size() == n);
  for (std::size_t i = 0; i < n; ++i) {
    check(within(tb.t[i], kTableMaxAbsTime_s) && within(tb.theta[i], kTableMaxAbsTheta_rad));
    check(within(tb.omega[i], kTableMaxAbsOmega_rad_per_s) &&
          within(tb.alpha[i], kTableMaxAbsAlpha_rad_per_s2));
    if (i > 0) check(tb.t[i] - tb.t[i - 1] >= kTableMinStep_s);
  }
  const control::ReferenceTable view = tb.view();
  check(control::reference_table_valid(view));
  control::ReferenceParams p;
  p.ref_kind = static_cast<control::real_t>(static_cast<int>(control::ReferenceKind::table));
  const double span = tb.t.back() - tb.t.front();
  for (int k = -2; k <= 66; ++k) {
    const auto r = control::reference_at(p, &view, tb.t.front() + span * k / 64.0);
    check(std::isfinite(r.theta_rad) && std::isfinite(r.omega_rad_per_s) &&
          std::isfinite(r.alpha_rad_per_s2));
  }
  check(std::isfinite(control::reference_peak_speed_rad_per_s(p, &view)));
}

void check_profile(const LoadProfile& p) {
  check(!p.points.empty());
  for (std::size_t i = 0; i < p.points.size(); ++i) {
    check(within(p.points[i].t_s, kProfileMaxAbsTime_s) &&
          within(p.points[i].T_N_m, kProfileMaxAbsTorque_N_m));
    if (i > 0) check(p.points[i].t_s > p.points[i - 1].t_s);
  }
  const double t0 = p.points.front().t_s, span = p.points.back().t_s - t0;
  for (int k = -2; k <= 66; ++k) check(within(p.torque_at(t0 + span * k / 64.0), kProfileMaxAbsTorque_N_m));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  if ((data[0] & 1) == 0) {
    const auto r = parse_reference_table_csv(text);
    if (const auto* tb = std::get_if<OwnedReferenceTable>(&r)) check_table(*tb);
  } else {
    const auto r = parse_load_profile_csv(text);
    if (const auto* p = std::get_if<LoadProfile>(&r)) check_profile(*p);
  }
  return 0;
}
