#include "control/vector_control.h"

namespace smc::control {

namespace {
constexpr real_t kTwoPi = real_t(6.283185307179586);
}  // namespace

CurrentLoopGains derive_current_loop(const DriveParams& p) noexcept {
  const real_t Ls = p.est_L_ls_H + p.est_L_m_H;
  const real_t Lr = p.est_L_lr_H + p.est_L_m_H;
  const real_t sigma = real_t(1) - p.est_L_m_H * p.est_L_m_H / (Ls * Lr);
  const real_t wc = kTwoPi * p.current_bandwidth_Hz;
  const real_t k = p.est_L_m_H / Lr;
  CurrentLoopGains g{};
  g.Kp_V_per_A = wc * sigma * Ls;
  g.Ki_V_per_A_s = wc * (p.est_R_s_Ohm + p.est_R_r_Ohm * k * k);
  g.sigma_Ls_H = sigma * Ls;
  g.Lm2_over_Lr_H = p.est_L_m_H * k;
  g.slip_gain_per_s = p.est_R_r_Ohm / Lr;
  g.pole_pairs = p.est_pole_pairs;
  g.decoupling = p.decoupling != real_t(0);
  g.delay_compensation = p.delay_compensation != real_t(0);
  return g;
}

}  // namespace smc::control
