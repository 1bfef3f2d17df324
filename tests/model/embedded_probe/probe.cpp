// Probe of the on-target plant, compiled by the Cortex-M4F cross compiler (embedded_probe.cmake):
// two entry points, so that a link that keeps only what one of them reaches shows what the
// per-tick step pulls in (no heap, no double) and what configure pulls in (no heap).
#include "model/embedded_plant.h"

namespace {
smc::model::EmbeddedPlant<float> g_plant;  // constant-initialised: no constructor runs at start-up
}

extern "C" int probe_configure() {
  smc::model::LoadParams load;
  load.condition = 2.0;  // the DC-motor load, the condition with the most to compute per step
  return static_cast<int>(g_plant.configure(smc::model::PlantParams{}, load));
}

extern "C" float probe_step(float v_ds_V, float v_qs_V, float t_mid_s) {
  g_plant.step(v_ds_V, v_qs_V, t_mid_s);
  return g_plant.i_ds_A() + g_plant.i_qs_A() + g_plant.theta_r_rad() + g_plant.omega_r_rad_per_s() +
         g_plant.Te_N_m();
}
