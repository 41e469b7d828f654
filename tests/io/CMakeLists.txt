# tests for io
sticky_add_test(trajectory_test SOURCES trajectory_test.cpp LIBS sticky_io)
sticky_add_test(files_test SOURCES files_test.cpp LIBS sticky_io)
sticky_add_test(output_plan_test SOURCES output_plan_test.cpp LIBS sticky_io)
