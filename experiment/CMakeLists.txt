# SPDX-License-Identifier: GPL-3.0-or-later
# The experiment runner (docs/architecture.md): loading a run's inputs, planning and running the
# runs of bench, bench-merge, sweep and tune on threads, their records, output directories,
# summaries and reports.
fuzzynav_add_module(experiment
  SOURCES rulebase_loader.cpp navigator_loader.cpp records.cpp summary.cpp runner.cpp inputs.cpp
          directory.cpp progress.cpp bench.cpp bench_report.cpp
          sweep_spec.cpp sweep.cpp sweep_report.cpp diff.cpp prepared_run.cpp explain.cpp trace_text.cpp
  PUBLIC_DEPS fuzzynav::report fuzzynav::sim fuzzynav::dsl fuzzynav::vehicle fuzzynav::common
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
