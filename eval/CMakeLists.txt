# eval depends on slam/core only: a metric must be usable on any TUM file from any SLAM system.
tessera_add_library(tessera_eval DEPS tessera_core)
