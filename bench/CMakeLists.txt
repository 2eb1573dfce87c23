# bench/: the boot-fill throughput benchmark. Not a test: run bench/run.sh.
add_executable(boot_fill boot_fill.c)
target_link_libraries(boot_fill PRIVATE elevsim_dem ${MATH_LIB})
# The box walls need the plane parts of dem/part.h; without them only --no-walls runs.
option(ELEVSIM_BENCH_WALLS "boot_fill: build the six box walls (needs dem/part.h planes)" ON)
if(ELEVSIM_BENCH_WALLS AND EXISTS ${PROJECT_SOURCE_DIR}/dem/include/dem/part.h)
  target_compile_definitions(boot_fill PRIVATE BOOT_FILL_HAVE_PARTS)
endif()

# The SIMD contact kernel of dem/src/force.c against its scalar form, bit for bit. Kept here with
# the benchmark that motivated the SIMD copy; it compiles a second copy of force.c, so it needs
# the private dem headers.
add_executable(t_dem_force_simd_bit_identical_to_scalar simd_matches_scalar.c)
target_include_directories(t_dem_force_simd_bit_identical_to_scalar PRIVATE
  ${PROJECT_SOURCE_DIR}/dem/src ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(t_dem_force_simd_bit_identical_to_scalar PRIVATE elevsim_dem PkgConfig::GSL
  ${MATH_LIB})
add_test(NAME dem.force.simd_kernel_bit_identical_to_scalar_1_and_2_threads
  COMMAND t_dem_force_simd_bit_identical_to_scalar)
set_tests_properties(dem.force.simd_kernel_bit_identical_to_scalar_1_and_2_threads PROPERTIES
  LABELS unit TIMEOUT 120)
add_subdirectory(drive) # bench/drive: drive_bench (owner: drive)
