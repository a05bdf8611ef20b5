// SPDX-License-Identifier: GPL-3.0-or-later
// fuzzynav info: what this build is made of (for bug reports and reproducibility notes).
#include <CLI/App.hpp>
#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <boost/version.hpp>
#include <fl/Headers.h>
#include <nlohmann/json.hpp>

#include <iostream>

#include "apps/command.hpp"
#include "apps/version.hpp"

namespace fuzzynav::app {
namespace {

nlohmann::json build_info() {
  return {
      {"fuzzynav", kVersion},
      {"compiler", __VERSION__},
      {"cplusplus", static_cast<long>(__cplusplus)},
      {"fuzzylite", fl::fuzzylite::version()},
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                    std::to_string(EIGEN_MINOR_VERSION)},
      {"boost", std::to_string(BOOST_VERSION / 100000) + "." + std::to_string(BOOST_VERSION / 100 % 1000) +
                    "." + std::to_string(BOOST_VERSION % 100)},
      {"nlohmann_json", std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_MINOR) + "." +
                            std::to_string(NLOHMANN_JSON_VERSION_PATCH)},
      {"cli11", CLI11_VERSION},
  };
}

const CommandRegistration registration{Command{
    "info", "Print the versions of fuzzynav and the libraries it was built with", 900,
    [](CLI::App& sub) -> Runner {
      auto json = std::make_shared<bool>(false);
      sub.add_flag("--json", *json, "Print the information as JSON");
      return [json] {
        const nlohmann::json info = build_info();
        if (*json) {
          std::cout << info.dump(2) << "\n";
        } else {
          for (const auto& [key, value] : info.items())
            std::cout << key << ": " << (value.is_string() ? value.get<std::string>() : value.dump()) << "\n";
        }
        return kSuccess;
      };
    }}};

}  // namespace
}  // namespace fuzzynav::app
