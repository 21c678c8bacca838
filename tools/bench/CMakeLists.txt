# The benchmark: telemetry, score and outliers, the run protocol, and the result files (docs/RULES.md, "The benchmark"). The HTML report
# inlines the charting library from vendor/ (npm: chart.js, chartjs-plugin-zoom, hammerjs; see vendor/fetch.sh).
set(vendor ${CMAKE_CURRENT_SOURCE_DIR}/vendor)
set(report_js ${vendor}/hammer.min.js ${vendor}/chart.umd.min.js ${vendor}/chartjs-plugin-zoom.min.js)
set(report_js_h ${CMAKE_CURRENT_BINARY_DIR}/report_js.h)
add_custom_command(OUTPUT ${report_js_h}
  COMMAND ${CMAKE_COMMAND} -DOUT=${report_js_h} -DNAME=kReportJs "-DINPUTS=${report_js}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${report_js} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding the report's charting library"
  VERBATIM)

radiance_component(NAME bench FOLDER tools/bench PUBLIC_HEADERS bench.h reference.h
  SOURCES score.cpp telemetry_csv.cpp protocol.cpp results.cpp accuracy.cpp accuracy_page.cpp interleave.cpp
  reference.cpp ${report_js_h}
  DEPENDS base frame replay PRIVATE_LIBS fmt::fmt nlohmann_json::nlohmann_json PkgConfig::XXHASH)
target_include_directories(radiance_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
