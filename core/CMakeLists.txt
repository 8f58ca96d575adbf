# core/: the fusion core. May use Eigen, Ceres, OpenCV and its own io/ and
# geometry/; never sim/ or eval/, never truth/.
add_subdirectory(geometry)
add_subdirectory(io)
add_subdirectory(gpr)
add_subdirectory(vo)
add_subdirectory(fusion)
