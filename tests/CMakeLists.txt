# Tests mirror the source tree; ctest names are module/test, labels unit,
# integration and slow (`make check` leaves slow out).
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(eval)
