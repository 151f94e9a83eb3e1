
uwb_add_test(NAME linktrack_cli_test SOURCES linktrack_cli_test.cc LIBS uwb::io)
uwb_add_test(NAME generate_cli_test SOURCES generate_cli_test.cc LIBS uwb::io)
uwb_add_test(NAME localize_cli_test SOURCES localize_cli_test.cc LIBS uwb::io)
uwb_add_test(NAME dataset_cli_test SOURCES dataset_cli_test.cc LIBS uwb::io)
uwb_add_test(NAME stress_cli_test SOURCES stress_cli_test.cc LIBS uwb::io)
