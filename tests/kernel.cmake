# Kernel tests beyond the unit set: accuracy on the real FEMA records (slow).
isw_add_test(convergence LABELS slow)
