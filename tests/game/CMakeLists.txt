# whole games: the session with the robot, its controller and a scripted partner
sticky_add_test(session_test SOURCES session_test.cpp LIBS sticky_game LABELS game)
# the partner's hand taken over by a user (the window's mouse)
sticky_add_test(user_partner_test SOURCES user_partner_test.cpp LIBS sticky_game LABELS game)
sticky_add_test(controller_data_test SOURCES controller_data_test.cpp LIBS sticky_game LABELS game)
# the partner zoo: loops x presses x stances x delays x handovers, the robot carrying them on;
# label zoo: the ASan pass of .ci/run leaves it out (session_test runs the same code)
sticky_add_test(partner_zoo_test SOURCES partner_zoo_test.cpp LIBS sticky_game LABELS zoo)
# half-hour sessions with small memory bounds: label soak, left out of scripts/test.sh and run
# by .ci/run on the Release build
sticky_add_test(soak_test SOURCES soak_test.cpp LIBS sticky_game LABELS soak)
# the golden run's hashes (tests/game/golden_test.cpp says how to change them)
sticky_add_test(golden_test SOURCES golden_test.cpp LIBS sticky_game LABELS game)
