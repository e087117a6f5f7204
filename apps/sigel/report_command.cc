// sigel report: the options of report::WriteReport (report/html_report.h), and what it says.
#include <cstdint>
#include <memory>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "apps/sigel/commands.h"
#include "sigel/report/html_report.h"

namespace sigel::app {

void AddReportCommand(CLI::App& app) {
  auto o = std::make_shared<report::ReportDef>();
  CLI::App* cmd = app.add_subcommand("report", "an HTML report (with SVG charts and CSV statistics) of experiments");
  cmd->add_option("dirs", o->dirs, "output folders of sigel run")->required();
  cmd->add_option("--out", o->out, "the HTML file")->capture_default_str();
  CLI::Option* evaluations =
      cmd->add_option("--evaluations", o->evaluations,
                      "cut every run after the generation in which its evaluations reach N, to compare on one budget")
          ->check(CLI::Range(std::int64_t{1}, std::int64_t{1'000'000'000'000}));
  cmd->add_flag("--equal-evaluations", o->equal_evaluations,
                "cut every run at the evaluations of the run that made the fewest")
      ->excludes(evaluations);
  cmd->callback([o] { fmt::print("{}", report::WriteReport(*o)); });
}

}  // namespace sigel::app
