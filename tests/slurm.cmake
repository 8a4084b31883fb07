# slurm.cmake - sweeps under a real Slurm (a private single-node cluster that the test
# installs when needed and starts, requeues, time-limit signals, resume). It takes minutes and
# runs alone because its timing (a signal mid-sweep) assumes both cores.
isw_add_script_test(slurm_requeue slurm_requeue.sh LABELS slurm)
set_tests_properties(slurm_requeue PROPERTIES TIMEOUT 1500 RUN_SERIAL TRUE PROCESSORS 2)

# slurm/submit's script and its input checks, without a Slurm (a second or so).
isw_add_script_test(slurm_submit slurm_submit.sh LABELS script)
