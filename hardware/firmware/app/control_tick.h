#pragma once
// The seam of the drive integration: control_tick() is the firmware's work in the control timer
// interrupt, once per control tick (board::init's control_Hz, 10 kHz: the current-loop rate). Empty
// for now. The drive (control::Drive with the on-target plant) goes here: read the sensors (or the
// plant), run the current loop every tick and the position controller every position_divider-th,
// write the outputs. It runs at the highest priority and must finish well within a tick (100 µs:
// 2500 core cycles at 25 MHz); what it shares with the main loop (the session's TargetBackend: gains
// in, samples out) goes through single-producer structures, never a lock or a heap.
namespace smc::fw {

void control_tick() noexcept;

}  // namespace smc::fw
