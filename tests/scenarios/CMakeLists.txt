# tests for scenarios: one executable per source file of engine/scenarios (no Bullet)
sticky_add_test(scenario_test SOURCES scenario_test.cpp LIBS sticky_scenarios LABELS scenarios)
sticky_add_test(partner_script_test SOURCES partner_script_test.cpp LIBS sticky_scenarios
  LABELS scenarios)
