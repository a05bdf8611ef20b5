# SPDX-License-Identifier: GPL-3.0-or-later
# The soak test (issue 10): hundreds of closed-loop runs over randomised worlds, in its own
# executable so it can run alone: ctest --preset release -R '^soak:'.
fuzzynav_add_test(soak
  SOURCES test_soak.cpp
  LIBS fuzzynav::sim fuzzynav::dsl)
