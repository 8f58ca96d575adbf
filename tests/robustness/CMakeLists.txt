trisense_test(NAME robustness/inputs SOURCES inputs_test.cc DEPS trisense_core_io nlohmann_json::nlohmann_json LABELS integration)
trisense_test(NAME robustness/faults SOURCES faults_test.cc DEPS trisense_core_io nlohmann_json::nlohmann_json LABELS integration)
