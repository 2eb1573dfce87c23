# bench/drive: the drive train's cost (issue #3: x real time vs belt nodes; issue #4: cost per
# coupled call). Not a test: run bench/drive/run.sh.
add_executable(drive_bench drive_bench.c)
target_link_libraries(drive_bench PRIVATE elevsim_models elevsim_drive ${MATH_LIB})
