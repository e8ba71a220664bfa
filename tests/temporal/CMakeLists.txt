coba_test(test_temporal_algebra SOURCES test_algebra.cpp DEPS coba::temporal)
