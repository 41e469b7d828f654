# tests of the test support itself: the Eigen matchers and how gtest prints Eigen values
sticky_add_test(eigen_matchers_test SOURCES eigen_matchers_test.cpp LABELS support)
