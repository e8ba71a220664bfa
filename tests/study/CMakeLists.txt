find_package(Threads REQUIRED)  # the concurrency test runs run_process from several threads
coba_test(test_study SOURCES test_process.cpp DEPS coba::study Threads::Threads)
