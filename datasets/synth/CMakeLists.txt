# Synthetic dynamic planar sequences and augmentation of real ones (issue: synthetic data).
tessera_add_library(tessera_synth DEPS tessera_datasets tessera_render nlohmann_json::nlohmann_json
  Threads::Threads)
