# sim/: the synthetic world and its sensors. May use core/io and core/geometry
# (the shared formats and types), Embree and OSMesa; never fusion code.
# No contraction of a * b + c into one rounding: the renderer's and the
# texture's loops come in target_clones for several instruction sets (AVX-512
# has fused multiply-adds, the others not), and each clone must give the same
# bytes.
add_compile_options(-ffp-contract=off)
add_subdirectory(scenario)
add_subdirectory(surface)
add_subdirectory(world)
add_subdirectory(trajectory)
add_subdirectory(camera)
add_subdirectory(encoder)
add_subdirectory(gpr)
add_subdirectory(raster)
add_subdirectory(dataset)
