# gleanmer-power-table: inspect the resolved energy tables.
gleanmer_app(gleanmer-power-table SOURCES src/main.cpp LIBS gleanmer::power gleanmer::platform CLI11::CLI11)
