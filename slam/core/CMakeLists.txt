tessera_add_library(tessera_core DEPS Eigen3::Eigen yaml-cpp fmt::fmt)
