# SPDX-License-Identifier: GPL-3.0-or-later
# Tuning (`fuzzynav tune`, docs/tuning.md): the parameter space of a rulebase (constraints,
# mirror ties), the data and suite objectives, the pagmo2 and NLopt drivers, the resumable
# history, the outputs and report. pagmo (Boost.Serialization, TBB, Eigen) and NLopt are PRIVATE:
# only optimiser.cpp includes pagmo and only local_search.cpp includes NLopt; no header here
# includes either.
fuzzynav_add_module(tune
  SOURCES parameters.cpp mirror.cpp pool.cpp data.cpp suite_objective.cpp history.cpp optimiser.cpp
          local_search.cpp tune.cpp outputs.cpp report.cpp
  PUBLIC_DEPS fuzzynav::experiment fuzzynav::report fuzzynav::sim fuzzynav::dsl fuzzynav::fuzzy_engine fuzzynav::common
  PRIVATE_DEPS Pagmo::pagmo PkgConfig::NLOPT_CXX nlohmann_json::nlohmann_json)
