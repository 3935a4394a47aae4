# gleanmer-power-estimate: energy of the golden model's work under the tables.
gleanmer_app(gleanmer-power-estimate SOURCES src/main.cpp
  LIBS gleanmer::power gleanmer::platform gleanmer::scenarios gleanmer::apps_common CLI11::CLI11)
