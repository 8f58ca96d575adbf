trisense_test(NAME eval/cli/errors SOURCES cli/errors_test.cc DEPS trisense_core_io LABELS integration)
trisense_test(NAME eval/cli/radargram SOURCES cli/radargram_test.cc DEPS trisense_core_io LABELS integration)
trisense_test(NAME eval/cli/run SOURCES cli/run_test.cc DEPS trisense_core_io nlohmann_json::nlohmann_json LABELS integration)
