# Tests mirror the source tree; ctest names are module/test, labels unit,
# integration and slow (`make check` leaves slow out).
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(robustness)
trisense_test(NAME architecture/module_rules SOURCES architecture/module_rules_test.cc LABELS unit)
# No function over 80 lines but key tables (the counting rule is in the test).
trisense_test(NAME style/function_length SOURCES style/function_length_test.cc LABELS style)

# `unit_tests` builds the unit-labelled executables only: what the sanitizer
# build of `make check` runs (ctest --preset asan -L unit).
get_property(unit_tests GLOBAL PROPERTY TRISENSE_UNIT_TESTS)
add_custom_target(unit_tests DEPENDS ${unit_tests})

# The sources against .clang-format (clang-format-14, Debian's).
add_test(NAME style/clang_format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/style/clang_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(style/clang_format PROPERTIES LABELS style)
