# gleanmer::report: presentation helpers for what the tools show a person, with no knowledge of
# what they show: SVG charts (bar, line, scatter, tornado, occupancy grid), self-contained HTML
# pages from Markdown, and the terminal progress bar.
# Plain C++, no SystemC, no third-party libraries.
gleanmer_library(report SOURCES src/svg.cpp src/html.cpp src/progress_bar.cpp)
