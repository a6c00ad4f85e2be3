find_package(GTest REQUIRED)
include(GoogleTest)

# One executable per test file (tests/<area>/test_<name>.cpp -> test_<area>_<name>), so a
# failing build or crash in one area does not hide the others. Files under tests/validation/
# are long physics runs: labelled "validation" and left out of the default test preset.
set(GRANFLOW_TEST_TMPDIR ${CMAKE_BINARY_DIR}/test_tmp)
file(MAKE_DIRECTORY ${GRANFLOW_TEST_TMPDIR})
file(GLOB_RECURSE GRANFLOW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
foreach(src ${GRANFLOW_TEST_SOURCES})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${src})
  get_filename_component(area ${rel} DIRECTORY)
  get_filename_component(name ${src} NAME_WE)
  string(REPLACE "/" "_" area_id ${area})
  string(REPLACE "test_" "" short ${name})
  set(target test_${area_id}_${short})
  add_executable(${target} ${src})
  target_link_libraries(${target} PRIVATE granflow_lib GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE GRANFLOW_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                 GRANFLOW_BINARY="$<TARGET_FILE:granflow>")
  add_dependencies(${target} granflow)
  # ctest -j runs tests side by side on 2 cores: OpenMP threads that spin-wait at barriers
  # then starve each other (a 0.3 s test took 21 s), so tests wait passively. Their scratch
  # directories (std::filesystem::temp_directory_path) are under this build tree, so two
  # suites run at once (Release and ASan, or two checkouts) do not write each other's.
  set(scratch ENVIRONMENT_MODIFICATION TMPDIR=set:${GRANFLOW_TEST_TMPDIR})
  if(area MATCHES "^validation")
    gtest_discover_tests(${target} PROPERTIES LABELS validation ENVIRONMENT OMP_WAIT_POLICY=passive ${scratch}
                         DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${target} PROPERTIES LABELS unit ENVIRONMENT OMP_WAIT_POLICY=passive ${scratch}
                         DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
