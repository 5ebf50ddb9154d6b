# The header library as firmware uses it: compiled with -fno-exceptions and -fno-rtti, every
# filter made through its no-throw create() factory, invalid settings reported, not thrown; and
# the firmware path (tangent plane, increment builder) with docs/library.md's firmware loop,
# taken from the document at configure time so that the snippet cannot rot.
set(library_md ${PROJECT_SOURCE_DIR}/docs/library.md)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${library_md})
file(READ ${library_md} library_text)
string(FIND "${library_text}" "<!-- firmware-loop: begin" loop_at)
if(loop_at LESS 0)
  message(FATAL_ERROR "docs/library.md: the firmware-loop marker is missing")
endif()
string(SUBSTRING "${library_text}" ${loop_at} -1 loop_text)
string(FIND "${loop_text}" "```cpp\n" code_at)
math(EXPR code_at "${code_at} + 7")
string(SUBSTRING "${loop_text}" ${code_at} -1 loop_text)
string(FIND "${loop_text}" "\n```" code_end)
string(SUBSTRING "${loop_text}" 0 ${code_end} loop_code)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/library_md_firmware_loop.hpp
     CONTENT "// From docs/library.md (generated at configure time).\n#pragma once\n${loop_code}\n"
     @ONLY)

add_executable(firmware_no_exceptions_test no_exceptions_test.cpp firmware_path_test.cpp)
target_include_directories(firmware_no_exceptions_test PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(firmware_no_exceptions_test PRIVATE jaia_aie::jaia_aie)
# -O0: what this executable checks is how the headers compile without exceptions and RTTI, which
# the front end decides (a throw, a typeid or a dynamic_cast is an error at any level), and that
# every inline function they call links, which -O0 checks at least as well as -O2 (nothing is
# inlined away). The filters' numbers at the optimised build's levels are the other tests'.
# Half the compiler time of -O2, for a run of milliseconds (docs/testing.md, "CI duration").
target_compile_options(firmware_no_exceptions_test PRIVATE -fno-exceptions -fno-rtti -O0)
# One translation unit: both files instantiate the same filters.
set_target_properties(firmware_no_exceptions_test PROPERTIES UNITY_BUILD ${JAIA_AIE_UNITY_BUILD})
jaia_aie_set_warnings(firmware_no_exceptions_test)
add_test(NAME firmware_no_exceptions COMMAND firmware_no_exceptions_test)
set_tests_properties(firmware_no_exceptions PROPERTIES LABELS "core;realtime")
