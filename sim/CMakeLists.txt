# sim/: the synthetic world and its sensors. May use core/io and core/geometry
# (the shared formats and types), Embree and OSMesa; never fusion code.
add_subdirectory(scenario)
add_subdirectory(world)
add_subdirectory(trajectory)
add_subdirectory(camera)
add_subdirectory(encoder)
add_subdirectory(gpr)
add_subdirectory(raster)
add_subdirectory(dataset)
