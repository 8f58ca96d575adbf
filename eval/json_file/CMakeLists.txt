trisense_library(NAME eval_json_file SOURCES json_file.cc PUBLIC_DEPS trisense_core_io
                     nlohmann_json::nlohmann_json)
