#pragma once
// Commissioning verdicts (issue 11, section 0): what the target's commissioning tests
// (control/ident_sequence.h, ident.commission) recorded, checked against what the drive is configured
// with. Host-side; `smc-sim commission` and `smc-link commission` both call it.
//
// Inputs: the recording of each test (RecordedRun: the drive's measured angle and synchronous-frame
//   currents on position ticks) with its scenario (what the drive was configured with: drive.*,
//   the sensors the user knows, ident.*).
// Outputs: per check a verdict pass / fail / inconclusive, the measured and the configured value and
//   a sentence a drives engineer acts on.
// Methods:
//   offsets (PWM off, at rest): the mean of i_dse, i_qse (the frame stays at theta_e = 0: the
//     stationary frame) are clarke(r_a, r_b, 0) of the residual offsets after the drive's own
//     compensation; r_b = sqrt(3) i_q, r_a = 1.5 i_d + r_b / 2 (the q sign undone for phase order
//     acb). A common offset on all three phases is invisible (Clarke removes it) and needs none.
//     Pass when |r| <= max(0.02 A, one ADC step).
//   rotate (open-loop current vector, the second half of the steady rotation): the travel ratio
//     rho = (drive's angle travel) p^ / (field's electrical travel) is +1 for a correct installation,
//     (L_enc / L_drive) (p^ / p) (1 - slip) in general, negative when the encoder counts against
//     the field. The rotor slips (an induction machine: it needs some torque against friction): at
//     the default 2 Hz and 8 A the measured slip (0.27 % on the paper machine) is well below the 2 % tolerance of |rho| = 1.
// What terminal data cannot tell apart, and how the verdict says so:
//   - a reversed encoder and two swapped motor phases both give rho < 0: encoder_direction fails
//     naming both fixes; phase_order is inconclusive (watch the shaft: only its true direction tells);
//   - wrong encoder lines and wrong pole pairs both scale |rho|: a whole number of pole pairs
//     (p^/|rho| within 2 % of an integer in 1..12) points at the pole pairs, a common encoder line
//     count (L_drive |rho| within 1 % of one) at the lines; when both explain it both checks are
//     inconclusive with both fixes (an index pulse or the nameplate decides).
#include <cmath>
#include <string>
#include <vector>

#include "identify/recorded_run.h"
#include "model/scenario.h"

namespace smc::identify {

enum class Verdict { pass, fail, inconclusive };
const char* verdict_name(Verdict v);

struct CommissionCheck {
  std::string name;  ///< offset_a, offset_b, encoder_direction, phase_order, encoder_lines, pole_pairs
  Verdict verdict = Verdict::inconclusive;
  double measured = NAN;    ///< what the installation has (NaN: not measured)
  double configured = NAN;  ///< what the drive is configured with
  std::string unit;
  std::string message;
};

struct RotationFigures {
  double travel_ratio = NAN;                      ///< rho (see above)
  double counts_per_electrical_revolution = NAN;  ///< in the drive's counts (NaN without lines)
};

/// The scenario of commissioning test `test` on `base`'s drive and machine: ident.commission set, the
/// run's length the test's, started at rest without flux (the same rule as on a target).
model::Scenario commission_test_scenario(const model::Scenario& base, control::CommissionTest test);

/// The offsets test's checks (offset_a, offset_b).
std::vector<CommissionCheck> check_offsets(const RecordedRun& run);
/// The rotate test's checks (encoder_direction, phase_order, encoder_lines, pole_pairs).
std::vector<CommissionCheck> check_rotation(const RecordedRun& run, RotationFigures* figures = nullptr);

bool all_pass(const std::vector<CommissionCheck>& checks);

/// DIR/commission.json: {"format": "smc-workbench-commissioning", "version": 1, "all_pass",
/// "checks": [{name, verdict, measured, configured, unit, message}], "travel_ratio",
/// "counts_per_electrical_revolution"} (NaN as null).
std::string commission_json(const std::vector<CommissionCheck>& checks, const RotationFigures& figures);
/// The tests' folder names under a commissioning folder, in the order they run.
inline constexpr control::CommissionTest kCommissionTests[] = {control::CommissionTest::offsets,
                                                               control::CommissionTest::rotate};

struct CommissionReport {
  std::vector<CommissionCheck> checks;
  RotationFigures figures;
  std::string error;  ///< a recording missing or unreadable, or commission.json not written
};
/// Reads DIR/offsets and DIR/rotate (samples.csv or recording.csv, with run.json's scenario), checks
/// them and writes DIR/commission.json.
CommissionReport commission_folder(const std::string& dir);

/// The table printed by both commands, one line per check.
std::string commission_table(const std::vector<CommissionCheck>& checks);

}  // namespace smc::identify
