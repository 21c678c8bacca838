# Bug reports (issue 14): the .rreport container (docs/REPORT_FORMAT.md), create and check over the frame::Renderer
# interface, `report info` and the check's offline HTML page. Renderers come from the caller (the command line in
# tools/cmd_report.cpp; the play window's F12 in tools/play/report_window.cpp), so no back end is a dependency.
radiance_component(NAME report FOLDER tools/report PUBLIC_HEADERS report.h
  SOURCES container.cpp report.cpp page.cpp
  DEPENDS base replay frame cli
  PRIVATE_LIBS fmt::fmt nlohmann_json::nlohmann_json PkgConfig::XXHASH PNG::PNG)
