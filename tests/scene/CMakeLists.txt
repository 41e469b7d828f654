# Tests of engine/scene (no GL).
