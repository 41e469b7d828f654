# tests for learning: one executable per source file of engine/learning
sticky_add_test(prototype_test SOURCES prototype_test.cpp LIBS sticky_learning)
sticky_add_test(params_test SOURCES params_test.cpp LIBS sticky_learning sticky_io)
sticky_add_test(memory_test SOURCES memory_test.cpp LIBS sticky_learning)
sticky_add_test(learner_test SOURCES learner_test.cpp LIBS sticky_learning sticky_scenarios)
sticky_add_test(learner_io_test SOURCES learner_io_test.cpp LIBS sticky_learning sticky_scenarios)
sticky_add_test(behaviour_test SOURCES behaviour_test.cpp LIBS sticky_learning sticky_scenarios sticky_io)
