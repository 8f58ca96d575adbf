trisense_library(NAME sim_world
  SOURCES deck_texture.cc world.cc
  PUBLIC_DEPS trisense_sim_scenario trisense_core_io Eigen3::Eigen)
# The texture's loops have AVX-512, AVX2 and baseline clones: no fused
# multiply-adds in any, so every machine renders the same bytes.
target_compile_options(trisense_sim_world PRIVATE -ffp-contract=off)
