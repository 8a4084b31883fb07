# slurm.cmake - sweeps under a real Slurm (a private single-node cluster that the test
# installs when needed and starts, requeues, time-limit signals, resume). It takes minutes and
# runs alone because its timing (a signal mid-sweep) assumes both cores.
isw_add_script_test(slurm_requeue slurm_requeue.sh LABELS slurm)
set_tests_properties(slurm_requeue PROPERTIES TIMEOUT 1500 RUN_SERIAL TRUE PROCESSORS 2)

# slurm/submit's script and its input checks, without a Slurm (a second or so).
isw_add_script_test(slurm_submit slurm_submit.sh LABELS script)

# Two nodes on this machine (network namespaces): one rank per node with srun and mpirun, a node
# failure with --requeue, a partition of rank 0's node (the lock's takeover), srun's signals.
isw_add_script_test(slurm_2node slurm_2node.sh LABELS slurm)
set_tests_properties(slurm_2node PROPERTIES TIMEOUT 1000 RUN_SERIAL TRUE PROCESSORS 2)
