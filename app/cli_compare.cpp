// `smc-sim compare`: the paper's matrix (controllers x load conditions) as a Markdown or CSV table,
// next to the figures the paper reports (spec section 6).
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "app/cli.h"
#include "app/scenario_args.h"
#include "io/csv.h"
#include "model/runner.h"
#include "model/scenario_io.h"

namespace smc::app {
namespace {

struct CompareOptions {
  ScenarioArgs base;
  std::vector<std::string> controllers{"hosm", "sgn", "slotine", "ppi"};
  std::vector<std::string> conditions{"nominal", "inertia", "dcload"};
  std::string format = "md";
};

// The paper's experimental figures (Figs. 12-13); empty where the paper gives none.
bool in_paper(const std::string& c) {
  return c == "hosm" || c == "sgn" || c == "slotine" || c == "ppi";
}

std::string paper_theta(const std::string& c, const std::string& cond) {
  if (!in_paper(c)) return "";
  if (cond == "nominal") return c == "ppi" ? "0.12" : "0.025";
  if (cond == "inertia") return c == "ppi" ? "0.12" : (c == "hosm" || c == "slotine") ? "0.05" : "";
  return "";
}
std::string paper_omega(const std::string& c, const std::string& cond) {
  if (!in_paper(c)) return "";
  if (cond != "nominal") return cond == "inertia" && c == "sgn" ? "~PPI's" : "";
  return c == "hosm" ? "0.40" : c == "slotine" ? "0.40" : c == "sgn" ? "1.0" : c == "ppi" ? "0.70" : "";
}
std::string paper_current(const std::string& c, const std::string& cond) {
  if (!in_paper(c)) return "";
  return cond == "nominal" ? "3.5" : cond == "inertia" ? "5.0" : "";
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

int run_compare(const CompareOptions& o) {
  const bool md = o.format == "md";
  std::ostringstream out;
  // No '|' in the names: they are Markdown table cells.
  const char* cols[] = {"controller",
                        "condition",
                        "theta_err max [rad]",
                        "paper",
                        "omega_err max [rad/s]",
                        "paper",
                        "i*_qse max [A]",
                        "paper (within)",
                        "s max [rad/s]",
                        "TV(i*) [A/s]",
                        "RMS(i* - mean) [A]",
                        "verdict"};
  // A row: Markdown cells, or CSV fields through io/csv.h (quoted when a cell needs it).
  const auto row = [&out, md](const auto& cells) {
    if (md) {
      for (const auto& c : cells) out << "| " << c << " ";
      out << "|\n";
      return;
    }
    std::string line;
    io::CsvWriter w(line);
    for (const auto& c : cells) w.field(c);
    w.end_row();
    out << line;
  };
  row(cols);
  if (md) {
    for (std::size_t k = 0; k < std::size(cols); ++k) out << "|---";
    out << "|\n";
  }
  int failures = 0;
  for (const auto& cond : o.conditions) {
    for (const auto& c : o.controllers) {
      ScenarioArgs a = o.base;
      a.controller = c;
      a.condition = cond;
      auto s = resolve_scenario(a);
      if (!s) return 2;
      const auto r = model::run_scenario(*s);
      const auto& m = r.metrics;
      if (!r.verdict.empty()) ++failures;
      const std::string cells[] = {
          c,
          cond,
          fmt(m.theta_err_max_rad),
          paper_theta(c, cond),
          fmt(m.omega_err_max_rad_per_s),
          paper_omega(c, cond),
          fmt(m.i_qse_ref_max_A),
          paper_current(c, cond),
          fmt(m.s_max_rad_per_s),
          fmt(m.chattering_tv_A_per_s),
          fmt(m.chattering_rms_A),
          r.verdict.empty() ? "tracked" : (r.outcome.fault ? "diverged" : "tracking lost")};
      row(cells);
    }
  }
  std::cout << out.str();
  if (failures)
    std::cerr << "note: " << failures << " run(s) did not track the reference (see the verdict column)\n";
  return 0;
}

}  // namespace

void add_compare_command(CLI::App& app, Runner& runner) {
  auto o = std::make_shared<CompareOptions>();
  auto* cmd = app.add_subcommand("compare",
                                 "The paper's comparison: controllers x load conditions, a table of metrics");
  add_scenario_options(cmd, o->base, /*positional=*/false);
  cmd->add_option("--controllers", o->controllers, "Controllers to compare")->capture_default_str();
  cmd->add_option("--conditions", o->conditions, "Load conditions")->capture_default_str();
  cmd->add_option("--format", o->format, "md or csv")
      ->check(CLI::IsMember({"md", "csv"}))
      ->capture_default_str();
  cmd->callback([o, &runner] { runner = [o] { return run_compare(*o); }; });
}

}  // namespace smc::app
