find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(unit_tests
  unit/synthetic.cpp
  unit/test_slab.cpp
  unit/test_phase.cpp
  unit/test_parser.cpp
  unit/test_profiles.cpp
  unit/test_balance.cpp
  unit/test_bulk.cpp
  unit/test_network.cpp
  unit/test_vtk.cpp
  unit/test_flowcurve.cpp
  unit/test_steady.cpp
  unit/test_block_stats.cpp
  unit/test_csv_table.cpp
)
target_link_libraries(unit_tests PRIVATE chutepost_core GTest::gtest_main)
gtest_discover_tests(unit_tests)

# Smoke tests: small LIGGGHTS runs of the project's decks (smoke scene, one rank).
# make_states builds the shared base/bed/flow states once (a CTest fixture).
# Debian's interpreter, with the python3-numpy that install-deps.sh installs (a python3
# earlier on PATH, e.g. pyenv's, may lack it)
if(EXISTS /usr/bin/python3 AND NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(SMOKE_RUNS ${CMAKE_BINARY_DIR}/smoke-runs)
# PYTHONPATH: the tests import the workflow's scripts and its package (workflow/vibrochute),
# and the fabricated inputs more than one test folder uses (tests/fabricate.py)
set(PY_ENV "PYTHONPATH=${PROJECT_SOURCE_DIR}/workflow:${CMAKE_CURRENT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
set(SMOKE_ENV "VC_SMOKE_RUNS=${SMOKE_RUNS};VC_CHUTEPOST=$<TARGET_FILE:chutepost>;${PY_ENV}")
add_test(NAME smoke.states COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/smoke/make_states.py)
set_tests_properties(smoke.states PROPERTIES FIXTURES_SETUP smoke_states ENVIRONMENT "${SMOKE_ENV}"
                     RUN_SERIAL TRUE)
foreach(name flow_states vibration resume refusals physics steady cli plots hard_cases auto_cycles softening energy
             calibrate replicas extend_flow pack_state auto_flow docs foreign warm_start)
  add_test(NAME smoke.${name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/smoke/test_${name}.py -v)
  set_tests_properties(smoke.${name} PROPERTIES FIXTURES_REQUIRED smoke_states
                       ENVIRONMENT "${SMOKE_ENV}")
endforeach()
# The simple-shear cell of the master-curve constants (LAMMPS): needs no smoke states.
add_test(NAME smoke.master_curve COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/smoke/test_master_curve.py -v)
set_tests_properties(smoke.master_curve PROPERTIES ENVIRONMENT "${SMOKE_ENV}")
# vibration and resume both add cases to the shared tree through make: not at once.
set_tests_properties(smoke.vibration smoke.resume smoke.plots smoke.auto_cycles smoke.calibrate
                     smoke.replicas smoke.docs PROPERTIES RESOURCE_LOCK smoke_tree)

# The workflow's pure-Python pieces on fabricated inputs.
foreach(name findings flow_check flow_history progress master_fit master_defaults pack_window stats
             compare_profiles prune_dumps documented_make documented_scripts window_scatter cycles_done
             preset_rule fast_path identity per_angle not_finished statements resolution record run_table
             preset_compare other_start window_check headline package_index vib_from rejudge common_window)
  add_test(NAME workflow.${name}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/workflow/test_${name}.py -v)
  set_tests_properties(workflow.${name} PROPERTIES ENVIRONMENT "VC_CHUTEPOST=$<TARGET_FILE:chutepost>;${PY_ENV}")
endforeach()

# Formatting: the C++ sources follow .clang-format.
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  file(GLOB_RECURSE FORMATTED_SOURCES ${PROJECT_SOURCE_DIR}/postproc/*.cpp ${PROJECT_SOURCE_DIR}/postproc/*.hpp
       ${PROJECT_SOURCE_DIR}/tests/unit/*.cpp ${PROJECT_SOURCE_DIR}/tests/unit/*.hpp)
  add_test(NAME format.clang_format COMMAND ${CLANG_FORMAT} --dry-run -Werror ${FORMATTED_SOURCES})
endif()
