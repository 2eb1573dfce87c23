# bench/: the boot-fill throughput benchmark. Not a test: run bench/run.sh.
add_executable(boot_fill boot_fill.c)
target_link_libraries(boot_fill PRIVATE elevsim_dem ${MATH_LIB})
if(ELEVSIM_MPI) # mpirun -np N boot_fill: the DEM over N ranks
  target_compile_definitions(boot_fill PRIVATE BOOT_FILL_MPI)
endif()
# The box walls need the plane parts of dem/part.h; without them only --no-walls runs.
option(ELEVSIM_BENCH_WALLS "boot_fill: build the six box walls (needs dem/part.h planes)" ON)
if(ELEVSIM_BENCH_WALLS AND EXISTS ${PROJECT_SOURCE_DIR}/dem/include/dem/part.h)
  target_compile_definitions(boot_fill PRIVATE BOOT_FILL_HAVE_PARTS)
endif()

add_subdirectory(drive) # bench/drive: drive_bench (owner: drive)
