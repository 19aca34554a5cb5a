# Cross-module tests: protocol golden frames, the pty link, fuzz harnesses, benchmarks.
add_library(cyclops_pty_shim SHARED support/pty_shim.c)
target_link_libraries(cyclops_pty_shim PRIVATE ${CMAKE_DL_LIBS})
# The shim runs inside sanitized test processes but must not itself be instrumented.
target_compile_options(cyclops_pty_shim PRIVATE -fno-sanitize=all)
target_link_options(cyclops_pty_shim PRIVATE -fno-sanitize=all)
cyclops_set_warnings(cyclops_pty_shim)

cyclops_add_gtest(golden_frames_test
  SOURCES protocol/golden_test.cpp
  LIBS cyclops_opencr_link cyclops_fw_core cyclops_fw_fakes
  LABELS protocol)
target_compile_definitions(golden_frames_test PRIVATE
  CYCLOPS_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/protocol/golden")

cyclops_program(_opencr_host cyclops-opencr-host)
cyclops_add_gtest(pty_link_test
  SOURCES protocol/pty_link_test.cpp
  LIBS cyclops_opencr_link cyclops_serial
  LABELS protocol
  ENVIRONMENT "${CYCLOPS_PTY_SHIM_ENV}")
target_compile_definitions(pty_link_test PRIVATE
  CYCLOPS_OPENCR_HOST="${_opencr_host}")
add_dependencies(pty_link_test cyclops-opencr-host)

# Fuzz harnesses. With CYCLOPS_FUZZ (the fuzz preset, clang) they are libFuzzer binaries; in
# other host builds a small main replays their inputs, so every test run replays the corpora
# under that build's sanitizers.
set(CYCLOPS_FUZZ_HARNESSES
  frame_decoder differential nanopb_decode firmware_session jetson_session roundtrip)
set(CYCLOPS_FUZZ_CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus")

if(NOT CYCLOPS_FUZZ)
  # FuzzedDataProvider.h ships with clang (libclang-common-14-dev); gcc gets a copy in the
  # build tree, not the whole clang include directory, which would shadow gcc's own headers.
  file(GLOB _fdp "/usr/lib/llvm-*/lib/clang/*/include/fuzzer/FuzzedDataProvider.h")
  list(POP_BACK _fdp CYCLOPS_FUZZED_DATA_PROVIDER)
  if(NOT CYCLOPS_FUZZED_DATA_PROVIDER)
    message(FATAL_ERROR "fuzzer/FuzzedDataProvider.h not found: install clang (scripts/setup.sh)")
  endif()
  file(COPY "${CYCLOPS_FUZZED_DATA_PROVIDER}" DESTINATION "${CMAKE_CURRENT_BINARY_DIR}/fdp/fuzzer")
endif()

foreach(harness IN LISTS CYCLOPS_FUZZ_HARNESSES)
  add_executable(fuzz_${harness} fuzz/fuzz_${harness}.cpp)
  target_link_libraries(fuzz_${harness} PRIVATE cyclops_opencr_link cyclops_fw_core
    cyclops_fw_fakes)
  target_include_directories(fuzz_${harness} PRIVATE fuzz)
  cyclops_set_warnings(fuzz_${harness})
  if(CYCLOPS_FUZZ)
    target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer)
    set(replay_args -runs=0)
  else()
    target_sources(fuzz_${harness} PRIVATE fuzz/replay_main.cpp)
    target_include_directories(fuzz_${harness} SYSTEM PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/fdp")
    set(replay_args "")
  endif()
  add_test(NAME fuzz_replay_${harness}
    COMMAND fuzz_${harness} ${replay_args} "${CYCLOPS_FUZZ_CORPUS}/${harness}")
  set_tests_properties(fuzz_replay_${harness} PROPERTIES LABELS "fuzz;protocol")
endforeach()

add_executable(make_fuzz_seeds fuzz/make_seeds.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE cyclops_link)
cyclops_set_warnings(make_fuzz_seeds)

if(CYCLOPS_FUZZ)
  # cmake --build --preset fuzz --target fuzz-smoke   (FUZZ_SECONDS=60 by default)
  add_custom_target(fuzz-smoke
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run.sh" "${CMAKE_CURRENT_BINARY_DIR}"
            "${CYCLOPS_FUZZ_CORPUS}" ${CYCLOPS_FUZZ_HARNESSES}
    USES_TERMINAL)
  foreach(harness IN LISTS CYCLOPS_FUZZ_HARNESSES)
    add_dependencies(fuzz-smoke fuzz_${harness})
  endforeach()
endif()

if(CYCLOPS_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_link bench/bench_link.cpp)
  target_link_libraries(bench_link PRIVATE cyclops_fw_core benchmark::benchmark)
  target_include_directories(bench_link PRIVATE bench)
  cyclops_set_warnings(bench_link)
  add_executable(bench_sim_camera bench/bench_sim_camera.cpp)
  target_link_libraries(bench_sim_camera PRIVATE cyclops_sim_runner benchmark::benchmark)
  cyclops_set_warnings(bench_sim_camera)
  add_executable(bench_sim_rtf bench/bench_sim_rtf.cpp)
  target_link_libraries(bench_sim_rtf PRIVATE cyclops_sim_runner)
  target_compile_definitions(bench_sim_rtf PRIVATE CYCLOPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  cyclops_set_warnings(bench_sim_rtf)
  add_executable(bench_platoon_latency bench/bench_platoon_latency.cpp)
  target_link_libraries(bench_platoon_latency PRIVATE cyclops_platoon)
  cyclops_set_warnings(bench_platoon_latency)

  # Instruction counts are deterministic, so their budgets are tests, not timings.
  foreach(cost IN ITEMS fw_frame_cost fw_tick_cost)
    add_executable(bench_${cost} bench/${cost}.cpp)
    target_link_libraries(bench_${cost} PRIVATE cyclops_fw_core)
    target_include_directories(bench_${cost} PRIVATE bench)
    cyclops_set_warnings(bench_${cost})
  endforeach()
  add_test(NAME fw_drive_command_frame_budget
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/bench/cost.sh" "$<TARGET_FILE:bench_fw_frame_cost>"
            fw_drive_command_frame 1000 frame 5000)
  # Per 10 ms: the control tick with command handling (budget 3,000 = 0.14 % of the 216 MHz
  # core; each command carries its stop path, eight angles), and the same with 50 Hz telemetry,
  # whose nanopb encoding costs more than all the rest.
  add_test(NAME fw_tick_control_budget
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/bench/cost.sh" "$<TARGET_FILE:bench_fw_tick_cost>"
            fw_tick_control_and_commands_host 1000 tick 3000 commands)
  add_test(NAME fw_tick_budget
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/bench/cost.sh" "$<TARGET_FILE:bench_fw_tick_cost>"
            fw_tick_with_telemetry_host 1000 tick 7000)
  set_tests_properties(fw_drive_command_frame_budget fw_tick_control_budget fw_tick_budget
    PROPERTIES LABELS "bench;protocol")
endif()

# The Jetson tier's dependency rules (ARCHITECTURE.md section 2) on every include; lint.sh also
# checks the link graph.
add_test(NAME dependency_layers
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/support/check_layers_test.sh" "${PROJECT_SOURCE_DIR}")
set_tests_properties(dependency_layers PROPERTIES LABELS unit)

cyclops_program(_make_seeds make_fuzz_seeds)
add_test(NAME fuzz_seeds_current
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/fuzz/check_seeds.sh" "${_make_seeds}"
          "${CYCLOPS_FUZZ_CORPUS}")
set_tests_properties(fuzz_seeds_current PROPERTIES LABELS "fuzz;protocol")

cyclops_program(_link cyclops-link)
cyclops_program(_sim cyclops-sim)
add_test(NAME cli_contracts
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/apps/cli_errors.sh" "${_link}" "${_opencr_host}" "${_sim}")
set_tests_properties(cli_contracts PROPERTIES LABELS "unit")

# What follows runs programs against each other in real time, the firmware images under QEMU
# and the simulated platoon: the host's system tests, which need qemu-system-arm, the OpenCR
# toolchain and libnetfilter-queue. A cross build (the jetson preset) runs the unit and protocol
# tests under user-mode emulation, which keeps no real time; a build on the Jetson itself may
# leave them out too (docs/jetson.md).
if(CMAKE_CROSSCOMPILING)
  set(_system_tests_default OFF)
else()
  set(_system_tests_default ON)
endif()
option(CYCLOPS_SYSTEM_TESTS "Build the system tests (real-time processes, QEMU firmware, scenarios)"
       ${_system_tests_default})
if(NOT CYCLOPS_SYSTEM_TESTS)
  message(STATUS "System tests left out (CYCLOPS_SYSTEM_TESTS=OFF): fil_link_test, the one with "
    "the protocol label, runs the OpenCR image under qemu-system-arm; the rest are scenario, "
    "distributed, browser and fil tests, which run real-time processes or whole simulations")
endif()
if(CYCLOPS_SYSTEM_TESTS)
  # A simulator run with perception, recorded and replayed bit for bit (shorter in the debug
  # build, where perception is slow).
  if(NOT CYCLOPS_SANITIZE AND CMAKE_BUILD_TYPE MATCHES "Rel")
    set(CYCLOPS_REPLAY_SECONDS 8)
  else()
    set(CYCLOPS_REPLAY_SECONDS 2)
  endif()
  add_test(NAME sim_replay
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/apps/sim_replay.sh" "$<TARGET_FILE:cyclops-sim>"
            "${PROJECT_SOURCE_DIR}" ${CYCLOPS_REPLAY_SECONDS})
  set_tests_properties(sim_replay PROPERTIES LABELS "scenario" TIMEOUT 300)

  # cyclops-truck as a process on the virtual OpenCR's pty, with rendered camera frames.
  add_test(NAME truck_program
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/apps/truck_program.sh" "$<TARGET_FILE:cyclops-truck>"
            "$<TARGET_FILE:cyclops-opencr-host>" "$<TARGET_FILE:cyclops-sim>" "${PROJECT_SOURCE_DIR}"
            "$<TARGET_FILE:cyclops-rplidar-emu>")
  set_tests_properties(truck_program PROPERTIES LABELS "distributed" TIMEOUT 120
    ENVIRONMENT "${CYCLOPS_PTY_SHIM_ENV}")

  # cyclops-center and cyclops-truck as processes on the platoon network (DDS over loopback).
  add_test(NAME center_platoon
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/apps/center_platoon.sh" "$<TARGET_FILE:cyclops-center>"
            "$<TARGET_FILE:cyclops-truck>" "$<TARGET_FILE:cyclops-opencr-host>"
            "$<TARGET_FILE:cyclops-sim>" "$<TARGET_FILE:cyclops-rplidar-emu>" "${PROJECT_SOURCE_DIR}"
            203)
  set_tests_properties(center_platoon PROPERTIES LABELS "distributed" TIMEOUT 120
    ENVIRONMENT "${CYCLOPS_PTY_SHIM_ENV}")

  # The dashboard in headless Chromium, driving and e-stopping a live simulated platoon.
  add_test(NAME dashboard_browser
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/apps/dashboard_browser.sh" "$<TARGET_FILE:cyclops-center>"
            "$<TARGET_FILE:cyclops-sim>" "${PROJECT_SOURCE_DIR}" 204
            "${CMAKE_CURRENT_BINARY_DIR}/dashboard.png")
  set_tests_properties(dashboard_browser PROPERTIES LABELS "browser;distributed" TIMEOUT 120)

  # The same page against tests/browser/fake_centre.mjs (Node, the npm packages), so that it is
  # tested without the platoon; the whole page is saved as dashboard_fake.png (an artefact).
  find_program(CYCLOPS_NODE node)
  foreach(_package @foxglove/ws-protocol @foxglove/schemas ws uplot)
    if(NOT CYCLOPS_NODE OR NOT EXISTS "${PROJECT_SOURCE_DIR}/node_modules/${_package}/package.json")
      message(FATAL_ERROR "node and node_modules/${_package} are needed by dashboard_browser_fake: "
        "run scripts/setup.sh (it installs Node and runs npm ci)")
    endif()
  endforeach()
  add_test(NAME dashboard_browser_fake
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/apps/dashboard_browser_fake.sh" "${PROJECT_SOURCE_DIR}"
            "${CMAKE_CURRENT_BINARY_DIR}/dashboard_fake.png")
  set_tests_properties(dashboard_browser_fake PROPERTIES LABELS "browser" TIMEOUT 120)

  # A simulated run and a truck's replay as MCAP files, read by @mcap/core; and the centre's
  # live Foxglove server as @foxglove/ws-protocol's client sees it, a platoon driving.
  add_test(NAME sim_mcap
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/viewers/sim_mcap.sh" "$<TARGET_FILE:cyclops-sim>"
            "${PROJECT_SOURCE_DIR}" ${CYCLOPS_REPLAY_SECONDS})
  set_tests_properties(sim_mcap PROPERTIES LABELS "unit;scenario" TIMEOUT 300)
  add_test(NAME center_foxglove
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/viewers/center_foxglove.sh" "$<TARGET_FILE:cyclops-center>"
            "$<TARGET_FILE:cyclops-sim>" "${CYCLOPS_NODE}" "${PROJECT_SOURCE_DIR}" 206)
  set_tests_properties(center_foxglove PROPERTIES LABELS "unit;distributed" TIMEOUT 120)

  # The distributed simulation's delay injector (scripts/distributed-sim.sh --delay): NFQUEUE,
  # since this kernel has no netem.
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(NETFILTER_QUEUE REQUIRED IMPORTED_TARGET libnetfilter_queue)
  add_executable(net_delay support/net_delay.cpp)
  target_link_libraries(net_delay PRIVATE PkgConfig::NETFILTER_QUEUE)
  cyclops_set_warnings(net_delay)

  # The distributed simulation (scripts/distributed-sim.sh): cyclops-sim serves the world in real
  # time to three cyclops-truck processes. Only the optimised build keeps real time: a sanitised
  # one runs the world at a tenth of it.
  if(NOT CYCLOPS_SANITIZE AND CMAKE_BUILD_TYPE MATCHES "Rel")
    set(_domain 205)
    foreach(part scenario1 faults delay)
      add_test(NAME distributed_${part}
        COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/apps/distributed_platoon.sh" ${part}
                "${PROJECT_BINARY_DIR}" "${PROJECT_SOURCE_DIR}" ${_domain})
      set_tests_properties(distributed_${part} PROPERTIES LABELS "scenario;distributed"
        TIMEOUT 300 SKIP_RETURN_CODE 77 RESOURCE_LOCK real_time_processes)
      math(EXPR _domain "${_domain} + 1")
    endforeach()
  endif()

  # Firmware in the loop: the cross-built images (opencr preset) on QEMU's mps2-an500. The host
  # build builds them first, through the opencr preset, so one `cmake --workflow --preset host`
  # runs these too.
  find_program(CYCLOPS_QEMU_SYSTEM_ARM qemu-system-arm REQUIRED)
  set(CYCLOPS_QEMU_IMAGES "${CMAKE_SOURCE_DIR}/build/opencr/firmware-opencr/app/qemu")
  add_custom_target(firmware-images ALL
    COMMAND "${CMAKE_COMMAND}" --preset opencr
    COMMAND "${CMAKE_COMMAND}" --build --preset opencr
    WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}"
    COMMENT "Cross-building the firmware images (opencr preset)"
    USES_TERMINAL
    VERBATIM)

  cyclops_add_gtest(fil_link_test
    SOURCES fil/fil_link_test.cpp
    LIBS cyclops_opencr_link cyclops_serial
    LABELS fil protocol
    ENVIRONMENT "${CYCLOPS_PTY_SHIM_ENV}")
  target_compile_definitions(fil_link_test PRIVATE
    CYCLOPS_QEMU_SYSTEM_ARM="${CYCLOPS_QEMU_SYSTEM_ARM}"
    CYCLOPS_FW_QEMU_IMAGE="${CYCLOPS_QEMU_IMAGES}/cyclops-fw-qemu.elf")
  add_dependencies(fil_link_test firmware-images)
  set_tests_properties(fil_link_test PROPERTIES TIMEOUT 180)

  # The in-guest closed loop under -icount: deterministic emulated time.
  add_test(NAME fil_selftest
    COMMAND "${CYCLOPS_QEMU_SYSTEM_ARM}" -M mps2-an500 -display none -monitor none -serial null
            -semihosting-config enable=on,target=native -icount shift=3,sleep=off
            -kernel "${CYCLOPS_QEMU_IMAGES}/cyclops-fw-qemu-selftest.elf")
  set_tests_properties(fil_selftest PROPERTIES LABELS "fil" TIMEOUT 60
    PASS_REGULAR_EXPRESSION "selftest passed")

  # Instructions per 10 ms tick on the target build (Cortex-M7 code under QEMU -icount).
  add_test(NAME fil_tick_cost
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/fil/tick_cost.sh" "${CYCLOPS_QEMU_SYSTEM_ARM}"
            "${CYCLOPS_QEMU_IMAGES}/cyclops-fw-qemu-tick-cost.elf" 3500 8000)
  set_tests_properties(fil_tick_cost PROPERTIES LABELS "fil;bench" TIMEOUT 60)

  # The tests that run programs against each other in real time (ptys, DDS, a browser, QEMU)
  # take turns, so that `ctest -j` runs them beside the unit tests but never beside each other.
  set_tests_properties(truck_program center_platoon dashboard_browser dashboard_browser_fake
    center_foxglove
    fil_link_test fil_selftest PROPERTIES RESOURCE_LOCK real_time_processes)

  # The shipped simulation scenarios, run in lock step.
  cyclops_add_gtest(shipped_scenarios_test
    SOURCES scenario/shipped_scenarios_test.cpp
    LIBS cyclops_sim_runner
    LABELS scenario)
  target_compile_definitions(shipped_scenarios_test PRIVATE
    CYCLOPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # The same with the real perception in the loop: thousands of rendered frames, so optimised
  # builds only, one ctest entry per scenario.
  if(NOT CYCLOPS_SANITIZE AND CMAKE_BUILD_TYPE MATCHES "Rel")
    add_executable(perception_scenarios_test scenario/perception_scenarios_test.cpp)
    target_link_libraries(perception_scenarios_test PRIVATE cyclops_sim_runner GTest::gtest_main)
    target_compile_definitions(perception_scenarios_test PRIVATE
      CYCLOPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    cyclops_set_warnings(perception_scenarios_test)
    foreach(scenario PaperScenario1 PaperScenario2 DynamicRoiAtAShortGap CameraFreezeOnFv1
                     V2vLossOnFv1)
      add_test(NAME perception_scenario_${scenario}
        COMMAND perception_scenarios_test --gtest_brief=1
                --gtest_filter=PerceptionScenarios.${scenario})
      set_tests_properties(perception_scenario_${scenario} PROPERTIES LABELS scenario TIMEOUT 280)
    endforeach()
    # A fixed sample of the fault campaign (docs/safety-campaign.md): 70 runs over every fault
    # kind on every truck, the centre's e-stop and the obstacles, every speed, gap and stretch of
    # the lap; every run must pass the campaign's checks (the report lands in the build tree).
    add_test(NAME fault_campaign_sample
      COMMAND cyclops-sim sweep "${PROJECT_SOURCE_DIR}/config/sweeps/fault_campaign.yaml"
              --sample 70 --jobs 2 --out "${CMAKE_CURRENT_BINARY_DIR}/fault_campaign_sample")
    set_tests_properties(fault_campaign_sample PROPERTIES LABELS scenario TIMEOUT 600)
  endif()
endif()

cyclops_add_gtest(closed_loop_test
  SOURCES firmware/closed_loop_test.cpp
  LIBS cyclops_fw_core cyclops_fw_fakes cyclops_fw_plant
  LABELS unit)
