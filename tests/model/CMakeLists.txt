coba_test(test_model SOURCES test_model.cpp DEPS coba::model coba::proofs)
