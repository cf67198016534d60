# The fleet contract: the values station and vehicle exchange (plans, flight states, commands),
# defined once as the topics of idl/sunfleet.idl carry them. Pure: no DDS (common/dds converts).
sunfleet_library(fleet
  SOURCES src/contract.cpp
  DEPS Eigen3::Eigen)
