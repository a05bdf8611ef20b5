// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: the vehicle file reader (vehicle::parse_params), then what `fuzzynav drive`
// does with accepted parameters: write them back and drive a few hundred steps from rest.
//
// Invariants: the written file reads back and writes the same text; a step either gives a
// finite state or reports non_finite and leaves the state as it was (never a NaN state).
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz/fuzz_support.hpp"
#include "vehicle/model.hpp"
#include "vehicle/params_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace fuzzynav;
  const std::string_view text = fuzz::as_text(data, size);
  const vehicle::ParamsLoad loaded = vehicle::parse_params(text, "fuzz.json");
  fuzz::check_diagnostics(loaded.diagnostics, "fuzz.json", text, loaded.ok());
  if (!loaded.ok()) return 0;
  const vehicle::Params& params = *loaded.params;

  const std::string written = vehicle::params_to_json(params, "fuzz");
  const vehicle::ParamsLoad again = vehicle::parse_params(written, "again.json");
  FUZZ_CHECK_MSG(again.ok(), written + "\n" + dsl::format(again.diagnostics));
  FUZZ_CHECK_MSG(vehicle::params_to_json(*again.params, "fuzz") == written, written);

  // From rest, full speed forward on a turn (the drive command's open loop), on the floor the
  // file describes; at most 300 steps of the file's own step and integrator.
  const vehicle::Ground ground = vehicle::nominal_ground(params);
  vehicle::State state;
  const vehicle::Input input{20.0, 10.0};
  for (int k = 0; k < 300; ++k) {
    const vehicle::State before = state;
    if (vehicle::step(params, state, input, ground) != vehicle::StepStatus::ok) {
      FUZZ_CHECK(vehicle::is_finite(state));
      FUZZ_CHECK(state.x == before.x && state.u == before.u && state.omega_right == before.omega_right);
      break;
    }
    FUZZ_CHECK(vehicle::is_finite(state));
  }
  return 0;
}
