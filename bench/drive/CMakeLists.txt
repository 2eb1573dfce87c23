# bench/drive: the drive train's cost (x real time vs belt nodes; cost per
# coupled call). Not a test: run bench/drive/run.sh.
add_executable(drive_bench drive_bench.c)
target_link_libraries(drive_bench PRIVATE elevsim_models elevsim_drive ${MATH_LIB})
# Start-up with the quasi-static and the dq motor model side by side: CSV and PNG.
add_executable(motor_startup motor_startup.c)
target_link_libraries(motor_startup PRIVATE elevsim_models elevsim_drive PkgConfig::PLPLOT ${MATH_LIB})
target_include_directories(motor_startup PRIVATE ${PROJECT_SOURCE_DIR}/dem/src/common)
