noisebench_add_test(reports_test
  SOURCES stats_test.cpp tables_test.cpp report_test.cpp export_test.cpp browser_test.cpp report_fixture.cpp
          anytime_test.cpp anytime_report_test.cpp render_test.cpp store_flow_test.cpp trajectory_test.cpp
          file_names_test.cpp
  LIBRARIES noisebench::reports)
