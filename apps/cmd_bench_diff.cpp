// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav bench-diff DIR_A DIR_B --out DIR: two bench (or two sweep) outputs of the same suite
// compared run by run: per controller x mu the deltas, the runs gained and lost with their end
// reasons, DIR/diff.json and DIR/report.html with both traces on one map for every world that
// changed (experiment::diff_experiments). Exit 1 when the two are not comparable.
#include <CLI/App.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <thread>

#include "apps/cli_options.hpp"
#include "apps/command.hpp"
#include "experiment/diff.hpp"
#include "experiment/usage_error.hpp"
#include "report/html_report.hpp"

namespace fuzzynav::app {
namespace {

struct DiffOptions {
  std::string a, b, out;
  unsigned jobs = 0;
  std::size_t list = 20;
};

std::string end_of(const experiment::RunChange& c, bool a) {
  const std::string& reason = a ? c.end_reason_a : c.end_reason_b;
  const long collisions = a ? c.collisions_a : c.collisions_b;
  return reason + (collisions > 0 ? " (" + std::to_string(collisions) + " coll.)" : "");
}

int run_diff(const DiffOptions& o) {
  experiment::DiffRequest request;
  request.a = o.a;
  request.b = o.b;
  request.out = o.out;
  request.jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::optional<experiment::DiffOutcome> outcome;
  try {
    outcome = experiment::diff_experiments(request, std::cerr);
  } catch (const experiment::UsageError& e) {
    throw UsageError{e.what()};
  }
  if (!outcome) return kFailure;
  const experiment::DiffOutcome& d = *outcome;
  std::printf("bench-diff: %s, %zu runs compared (A: %s, B: %s)%s\n", d.name.c_str(), d.compared, o.a.c_str(),
              o.b.c_str(),
              d.only_a + d.only_b > 0 ? (", " + std::to_string(d.only_a) + " only in A, " +
                                         std::to_string(d.only_b) + " only in B")
                                            .c_str()
                                      : "");
  report::Table table;
  table.header = {"controller", "mu",    "runs",    "success A", "success B", "delta",
                  "collision",  "stuck", "score A", "score B",   "trip A",    "trip B"};
  table.numeric.assign(table.header.size(), true);
  table.numeric[0] = false;
  const auto pct = [](double r) { return report::format_number(100.0 * r, 1) + " %"; };
  const auto pts = [](double d) { return (d > 0 ? "+" : "") + report::format_number(100.0 * d, 1); };
  for (const auto& c : d.configurations)
    table.rows.push_back(
        {c.controller, experiment::mu_text(c.mu), std::to_string(c.a.runs), pct(c.a.success_rate()),
         pct(c.b.success_rate()), pts(c.b.success_rate() - c.a.success_rate()),
         pts(c.b.rate(c.b.collided) - c.a.rate(c.a.collided)), pts(c.b.rate(c.b.stuck) - c.a.rate(c.a.stuck)),
         report::format_number(c.a.mean_score(), 3), report::format_number(c.b.mean_score(), 3),
         c.paired_trips ? report::format_number(c.mean_trip_a, 1) : "-",
         c.paired_trips ? report::format_number(c.mean_trip_b, 1) : "-"});
  std::cout << report::format_text_table(table);
  for (const auto& [title, list] : {std::pair{"gained", &d.gained}, std::pair{"lost", &d.lost}}) {
    std::printf("%s: %zu run%s%s\n", title, list->size(), list->size() == 1 ? "" : "s",
                list->empty() ? "" : ":");
    for (std::size_t i = 0; i < list->size() && i < o.list; ++i) {
      const auto& c = (*list)[i];
      std::printf("  %s %s mu %s: %s -> %s\n", c.world.c_str(), c.controller.c_str(),
                  experiment::mu_text(c.mu).c_str(), end_of(c, true).c_str(), end_of(c, false).c_str());
    }
    if (list->size() > o.list)
      std::printf("  ... and %zu more (diff.json lists all)\n", list->size() - o.list);
  }
  if (!d.traces_note.empty()) std::fprintf(stderr, "bench-diff: note: %s\n", d.traces_note.c_str());
  const std::filesystem::path out(o.out);
  std::printf("worlds that changed: %zu (%zu drawn)\ndiff: %s\nreport: %s\n", d.worlds_changed, d.maps,
              (out / "diff.json").string().c_str(), (out / "report.html").string().c_str());
  return kSuccess;
}

const CommandRegistration registration{Command{
    "bench-diff", "Compare two bench (or sweep) outputs of one suite: deltas, runs gained and lost, maps", 64,
    [](CLI::App& sub) -> Runner {
      auto o = std::make_shared<DiffOptions>();
      sub.add_option("dir_a", o->a, "Output directory of fuzzynav bench or sweep (A, the reference)")
          ->required();
      sub.add_option("dir_b", o->b, "Output directory of the same suite or sweep (B, compared with A)")
          ->required();
      add_output_option(sub, o->out, "Output directory: diff.json, report.html")->required();
      sub.add_option("--jobs", o->jobs,
                     "Threads for re-making the changed runs' traces 1 to 1024 (default: all cores)")
          ->check(whole_number())
          ->check(CLI::Range(1u, 1024u));
      sub.add_option("--list", o->list,
                     "Runs gained and lost listed on stdout, each (default 20; diff.json has all)")
          ->check(whole_number());
      return [o] { return run_diff(*o); };
    }}};

}  // namespace
}  // namespace fuzzynav::app
