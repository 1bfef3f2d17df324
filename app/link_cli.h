#pragma once
// What the smc-link commands share (app/link_main.cpp parses the command line): the parsed
// arguments, the link's lifetime around a command's body, and the commands whose bodies live in
// their own files (link_run.cpp: run and capture; link_identify.cpp: identify, upload-estimates).
//
// Inputs: the parsed arguments. Outputs: the exit code (0 done, 1 link or target failure, 2 usage,
// 3 a run with samples missing, 4 no capture), what each command prints and writes.
#include <functional>
#include <string>
#include <vector>

#include "app/scenario_args.h"
#include "hardware/target_capture.h"
#include "hardware/target_link.h"

namespace smc::app {

struct LinkArgs {
  std::string endpoint;
  std::vector<std::string> items;  // keys or key=value
  app::ScenarioArgs scenario;
  std::string out;
  int decimation = 1;
  bool drive = false;
  int connect_timeout_s = 10;
  std::string key_file;           ///< the link's pre-shared key (hardware/key_auth.h); empty: none
  hardware::LinkOptions link;     ///< the timeouts below; connect/handshake from connect_timeout_s
  int handshake_timeout_ms = -1;  ///< -1: connect_timeout_s
  bool reconnect = false;
  std::vector<std::string> tests{"dc", "ac", "no_load", "coast"};  ///< identify: which, in order
  bool capture = false;  ///< `capture`: the run with a triggered capture armed
  hardware::CaptureRequest trigger;
};

// Exit code of a run that ended but whose samples are not all accounted for.
inline constexpr int kExitIncomplete = 3;

/// Runs `body` once the link is ready; every path ends the event loop with an exit code.
int with_link(const LinkArgs& a, std::function<void(hardware::TargetLink&, std::function<void(int)>)> body);

/// An upload's result on stderr.
void report_upload(const hardware::UploadResult& r);

/// `run` and `capture` (a.capture): upload the scenario's gains, run, record DIR/recording.csv and
/// DIR/run.json.
int link_run(const LinkArgs& a);
/// `identify`: the identification tests one after the other (hardware::IdentSession).
int link_identify(const LinkArgs& a);
/// `commission`: the commissioning tests recorded, then their verdicts (DIR/commission.json).
int link_commission(const LinkArgs& a);
/// `upload-estimates`: the scenario's drive.est_* with read-back.
int link_upload_estimates(const LinkArgs& a);

}  // namespace smc::app
