# tests for engine/control: the knots, gaze, the controller's limits and parameters
sticky_add_test(knots_test SOURCES knots_test.cpp LIBS sticky_control LABELS control)
sticky_add_test(gaze_test SOURCES gaze_test.cpp LIBS sticky_control LABELS control)
# the controller against the Bullet world it never links itself
sticky_add_test(controller_test SOURCES controller_test.cpp LIBS sticky_control sticky_sim
  LABELS control)
