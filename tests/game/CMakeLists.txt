# whole games: the session with the robot, its controller and a scripted partner
sticky_add_test(session_test SOURCES session_test.cpp LIBS sticky_game LABELS game)
