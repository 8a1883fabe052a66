# `pipegrasp batch` and the cached `run`, as a user runs them: reruns, changed inputs, kill -9,
# concurrent processes on one cache, shards and merge. The tests read caches with MemoStore.
if(TARGET pipegrasp)
  pipegrasp_add_test(batch_tests SOURCES batch_test.cpp LIBS pipegrasp_cache pipegrasp_core
                     nlohmann_json::nlohmann_json)
  add_dependencies(batch_tests pipegrasp)
  # Hostile input and faults: full disks (a tmpfs in a private mount namespace), bad --out,
  # kill -9 at every rename (strace), signals, directory loops.
  pipegrasp_add_test(batch_fault_tests SOURCES faults_test.cpp LIBS nlohmann_json::nlohmann_json)
  add_dependencies(batch_fault_tests pipegrasp)
  # The nightly batch as shipped: a feasible order per robot, its programs read back; one
  # process, so that the batch runs once for all of its tests.
  pipegrasp_add_test(nightly_programs_tests ONE_PROCESS NightlyPrograms
    SOURCES nightly_programs_test.cpp ${PROJECT_SOURCE_DIR}/tests/export/readers.cpp
    LIBS pipegrasp_kinematics yaml-cpp nlohmann_json::nlohmann_json)
  target_include_directories(nightly_programs_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/export)
  add_dependencies(nightly_programs_tests pipegrasp)
  # The context key itself, with an injected evaluator version: compiled from pipeline/.
  pipegrasp_add_test(cache_key_tests
    SOURCES cache_key_test.cpp ${PROJECT_SOURCE_DIR}/pipeline/cache_keys.cpp
            ${PROJECT_SOURCE_DIR}/pipeline/order_context.cpp
    LIBS pipegrasp_cache pipegrasp_parse pipegrasp_kinematics pipegrasp_collision
         pipegrasp_fea pipegrasp_evaluate pipegrasp_export)
  target_include_directories(cache_key_tests PRIVATE ${PROJECT_SOURCE_DIR}/pipeline)
  # The batch progress on an emulated terminal: compiled from pipeline/.
  pipegrasp_add_test(progress_tests SOURCES progress_test.cpp ${PROJECT_SOURCE_DIR}/pipeline/progress.cpp)
  target_include_directories(progress_tests PRIVATE ${PROJECT_SOURCE_DIR}/pipeline)
  # The real batch on a pseudo-terminal 80 columns wide (--jobs 2), and on a pipe.
  add_test(NAME batch.progress_on_a_terminal
           COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/progress_pty_test.py $<TARGET_FILE:pipegrasp> ${PROJECT_SOURCE_DIR})
  # run_order with a store: which records of each kind a run reads and writes.
  pipegrasp_add_test(order_run_cache_tests
    SOURCES order_run_cache_test.cpp ${PROJECT_SOURCE_DIR}/pipeline/order_run.cpp
            ${PROJECT_SOURCE_DIR}/pipeline/cache_keys.cpp ${PROJECT_SOURCE_DIR}/pipeline/order_context.cpp
            ${PROJECT_SOURCE_DIR}/pipeline/result_json.cpp
    LIBS pipegrasp_cache pipegrasp_parse pipegrasp_kinematics pipegrasp_collision
         pipegrasp_fea pipegrasp_evaluate pipegrasp_optimise pipegrasp_export nlohmann_json::nlohmann_json)
  target_include_directories(order_run_cache_tests PRIVATE ${PROJECT_SOURCE_DIR}/pipeline)
endif()
