# Tests for gleanmer::report: the charts' layout read back from the SVG text (labels, ticks, no
# overlapping or clipped text by the library's own width estimate) and the Markdown-to-HTML pages.
if(NOT TARGET gleanmer::report)
  return()
endif()
gleanmer_add_gtest(test_report_svg_layout SOURCES svg_layout_test.cpp LIBS gleanmer::report TIMEOUT 30)
gleanmer_add_gtest(test_report_html SOURCES html_test.cpp LIBS gleanmer::report TIMEOUT 30)
