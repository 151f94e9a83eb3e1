find_package(nlohmann_json REQUIRED)

uwb_add_test(NAME linktrack_cli_test SOURCES linktrack_cli_test.cc LIBS uwb::io)
uwb_add_test(NAME generate_cli_test SOURCES generate_cli_test.cc LIBS uwb::io)
uwb_add_test(NAME localize_cli_test SOURCES localize_cli_test.cc LIBS uwb::io)
uwb_add_test(NAME dataset_cli_test SOURCES dataset_cli_test.cc LIBS uwb::io)
uwb_add_test(NAME experiment_cli_test SOURCES experiment_cli_test.cc LIBS uwb::io nlohmann_json::nlohmann_json)
uwb_add_test(NAME layout_check_cli_test SOURCES layout_check_cli_test.cc LIBS uwb::io)
uwb_add_test(NAME stress_cli_test SOURCES stress_cli_test.cc LIBS uwb::io)
