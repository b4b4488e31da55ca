# lrnav report: unit tests of its CSV/JSON readers, PNG encoder, SVG plots and figures; an
# end-to-end test of the command on the fixtures in data/; a headless-Chromium test of the
# page (skips when chromium or python3 is missing).
lrnav_add_gtest(lrnav_report_tests
  SOURCES test_csv.cpp test_png.cpp test_svg.cpp test_json_metrics.cpp test_report_e2e.cpp test_report_browser.cpp
          report_test_util.cpp
  LIBS lrnav_test_support lrnav_firmware lrnav_os lrnav_test_paths)
add_dependencies(lrnav_report_tests lrnav)
target_compile_definitions(lrnav_report_tests PRIVATE
  LRNAV_REPORT_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  LRNAV_REPORT_BROWSER_CHECK="${CMAKE_CURRENT_SOURCE_DIR}/browser_check.py")
