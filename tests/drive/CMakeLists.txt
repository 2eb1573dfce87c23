# tests/drive: the drive train (issue #3). Each test names what it checks; tolerances and their
# reasons are in the files. Default suite < 2 min on 2 cores; longer runs are LABELS long.
elevsim_add_test(drive.motor.rated_point_within_1pct motor_rated.c)
elevsim_add_test(drive.belt.static_tension_within_0_5pct static_tension.c)
elevsim_add_test(drive.belt.axial_wave_speed_within_2pct wave_speed.c)
elevsim_add_test(drive.belt.transverse_frequency_within_2pct transverse_frequency.c)
elevsim_add_test(drive.belt.capstan_slip_ratio_within_2pct capstan.c)
elevsim_add_test(drive.energy.balance_within_0_5pct energy_balance.c)
elevsim_add_test(drive.elevator.empty_speed_vs_table_8_1_within_3pct table_8_1.c)
elevsim_add_test(drive.machine.bad_file_names_file_line_key bad_machine.c)
elevsim_add_test(drive.integrator.failure_reports_time_state_flag integrator_failure.c)
elevsim_add_test(drive.determinism.bit_identical_runs determinism.c)
elevsim_add_test(drive.effects.registry_contract effects_contract.c)
elevsim_add_test(drive.solver.klu_agrees_with_gmres_bandpre_on_startup solver_agreement.c TIMEOUT 60)
